<!-- Vibration-assisted drilling (the seed thesis's chapter 7): a vertical well drilled with an axial
     vibration tool above a three-span BHA, with and without a shock sub between the drill collars and
     the tool. Axial chain from the rig floor down: hoisting system (drill line + derrick spring) ->
     2000 m of 5 in drill pipe -> 120 m of 8 in drill collars -> shock sub -> sub housing -> vibration
     tool (agitator, pressure pulse x pump-open area) -> 28 m of BHA collars -> bit-rock law (tricone,
     3 lobes). The 28 m BHA is one MultiSpanBha (near-bit stabilizer at 1 m, string stabilizer at 10 m,
     top of the modelled collars pinned at 28 m) in two planes with axial DOFs: its axial force sets the
     lateral geometric stiffness at every instant and its lateral deflection shortens it (the
     axial-lateral coupling; end_prestress holds the static compression so the parts around it work
     about the static state). A Hertz wall contact with Hunt-Crossley damping at mid-span of each span,
     mud drag, and the rotating unbalance of a bent collar in span 3. Every parameter with its source and every figure: docs/studies/vibration-assisted-drilling.md.
     States are measured from the static equilibrium (weight, hook load and WOB balance there). SI units. -->
<model name="vibration_assisted_drilling">
  <!-- Well, string and mud: API RP 7G / Spec 5DP sizes -->
  <parameter name="D_hole" value="12.25*0.0254" unit="m" description="12-1/4 in hole"/>
  <parameter name="E" value="207e9" unit="Pa"/>
  <parameter name="rho" value="7850" unit="kg/m^3"/>
  <parameter name="mud_density" value="1200" unit="kg/m^3" description="10 ppg water-based mud"/>
  <parameter name="L_dp" value="2000" unit="m" description="drill pipe length"/>
  <parameter name="OD_dp" value="5*0.0254" unit="m" description="5 in, 19.5 lb/ft drill pipe"/>
  <parameter name="ID_dp" value="4.276*0.0254" unit="m"/>
  <parameter name="N_dp" value="70" unit="1" description="drill-pipe segments (convergence: docs)"/>
  <parameter name="L_dc" value="120" unit="m" description="drill collars above the shock sub"/>
  <parameter name="OD_dc" value="8*0.0254" unit="m" description="8 in x 2-13/16 in drill collar"/>
  <parameter name="ID_dc" value="2.8125*0.0254" unit="m"/>
  <parameter name="L_bha" value="28" unit="m" description="BHA below the tool: bit to the third stabilizer"/>
  <parameter name="g" value="9.81" unit="m/s^2"/>
  <!-- Weight on bit, shared by the bit, the lateral BHA and the shock sub's static load -->
  <parameter name="WOB" value="100e3" unit="N"/>
  <parameter name="RPM" value="100" unit="rev/min"/>
  <parameter name="W_below_sub" value="(rho - mud_density)*g*pi*(OD_dc^2 - ID_dc^2)/4*(L_bha + 3)" unit="N"
             description="buoyed weight of the tool housing and BHA below the sub"/>
  <!-- Surface: drill line and derrick in series, travelling block -->
  <parameter name="K_hoist" value="1e8" unit="N/m"/>
  <parameter name="C_hoist" value="1e5" unit="N*s/m"/>
  <!-- Shock sub: spring rate, damping, travel; "without" = a collar section of the same 3 m length -->
  <parameter name="log_K_sub" value="log10(5e6)" unit="1" description="sweep variable: K_SUB = 10^log_K_sub"/>
  <parameter name="K_SUB" value="10^log_K_sub" unit="N/m"/>
  <parameter name="C_sub" value="2e4" unit="N*s/m"/>
  <parameter name="travel_sub" value="0.127" unit="m" description="5 in free travel"/>
  <parameter name="K_rigid" value="E*pi*(OD_dc^2 - ID_dc^2)/4/3" unit="N/m" description="EA/L of 3 m of collar"/>
  <!-- Vibration tool: pressure pulse on the pump-open area, frequency from the flow rate. Its body is
       rigid (K_tool = K_rigid, damping 0) unless the pulses act across a compliant shock tool (case pumped_sub) -->
  <parameter name="K_tool" value="K_rigid" unit="N/m"/>
  <parameter name="C_tool" value="0" unit="N*s/m"/>
  <parameter name="dp_tool" value="3e6" unit="Pa"/>
  <parameter name="A_tool" value="0.005" unit="m^2"/>
  <parameter name="Q" value="0.04" unit="m^3/s" description="flow rate, 634 gal/min"/>
  <parameter name="f_per_Q" value="400" unit="Hz*s/m^3" description="tool frequency per flow: 16 Hz at Q"/>
  <!-- Bit and rock -->
  <parameter name="K_rock" value="5e8" unit="N/m"/>
  <parameter name="C_rock" value="1e5" unit="N*s/m"/>
  <parameter name="s0" value="1e-3" unit="m" description="bottom-hole pattern amplitude"/>
  <!-- Lateral BHA and walls -->
  <parameter name="c" value="(D_hole - OD_dc)/2" unit="m" description="radial clearance, 53.975 mm"/>
  <parameter name="Kc" value="5e9" unit="N/m^1.5" description="Hertz wall stiffness (as docs/studies/multi-span-bha.md)"/>
  <parameter name="lambda_c" value="0.5" unit="s/m" description="Hunt-Crossley damping: e = 0.8 at 0.4 m/s"/>
  <parameter name="NM" value="6" unit="1" description="lateral modes per plane"/>
  <!-- Span 3 (10..28 m) bowed by 7.5 mm at mid-span: its centrifugal load drives mode 1 like a point
       unbalance m_e e = mu_steel L3/2 x bow (the single-span study's argument) -->
  <parameter name="mu_steel" value="rho*pi*(OD_dc^2 - ID_dc^2)/4" unit="kg/m"/>
  <parameter name="m_unb" value="mu_steel*18/2" unit="kg"/>
  <parameter name="e_unb" value="0.0075" unit="m" description="bow of span 3, L3/2400"/>
  <parameter name="T_ss" value="5" unit="s" description="start of the steady-state window"/>
  <parameter name="t_run" value="10" unit="s"/>

  <component id="hoist" type="HoistingSpring" stiffness="K_hoist" damping="C_hoist"/>
  <component id="pipe" type="AxialRod" length="L_dp" youngs_modulus="E" density="rho" outer_diameter="OD_dp"
             inner_diameter="ID_dp" segments="N_dp" damping_per_length="20"/>
  <component id="collars" type="AxialRod" length="L_dc" youngs_modulus="E" density="rho" outer_diameter="OD_dc"
             inner_diameter="ID_dc" segments="8" damping_per_length="20" top_end="1"/>
  <component id="sub" type="ShockSub" stiffness="K_SUB" damping="C_sub" static_load="WOB - W_below_sub"
             compression_travel="travel_sub" extension_travel="0.0254"/>
  <component id="housing" type="AxialRod" length="3" youngs_modulus="E" density="rho" outer_diameter="OD_dc"
             inner_diameter="ID_dc" segments="1"/>
  <component id="tool" type="AxialVibrationTool" pressure_pulse="dp_tool" pump_open_area="A_tool" flow_rate="Q"
             frequency_per_flow="f_per_Q" stiffness="K_tool" damping="C_tool"/>
  <component id="bit" type="BitRock" wob="WOB" rock_stiffness="K_rock" rock_damping="C_rock"
             profile_amplitude="s0" rpm="RPM" lobes="3"/>
  <connect from="hoist.port" to="pipe.top"/>
  <connect from="pipe.bottom" to="collars.top"/>
  <connect from="collars.bottom" to="sub.top"/>
  <connect from="sub.bottom" to="housing.top"/>
  <connect from="housing.bottom" to="tool.top"/>
  <connect from="tool.bottom" to="bha.top"/>
  <connect from="bha.bottom" to="bit.bit"/>

  <component id="bha" type="MultiSpanBha" section1_length="L_bha" section1_outer_diameter="OD_dc"
             section1_inner_diameter="ID_dc" youngs_modulus="E" density="rho" mud_density="mud_density"
             stabilizer1_position="1" stabilizer2_position="10" bit_condition="0" top_condition="0" wob="WOB"
             elements_per_span="20" modes="NM" damping_ratio="0.01" mud_viscous_drag="10" drag_coefficient="1"
             planes="2" axial_segments="6" axial_damping_per_length="20" end_prestress="1">
    <point name="s1" x="0.5"/>
    <point name="s2" x="5.5"/>
    <point name="s3" x="19"/>
  </component>
  <component id="wall1" type="RadialContact" clearance="c" stiffness="Kc" damping="lambda_c" friction="0.2"
             collar_radius="OD_dc/2" rpm="RPM"/>
  <component id="wall2" type="RadialContact" clearance="c" stiffness="Kc" damping="lambda_c" friction="0.2"
             collar_radius="OD_dc/2" rpm="RPM"/>
  <component id="wall3" type="RadialContact" clearance="c" stiffness="Kc" damping="lambda_c" friction="0.2"
             collar_radius="OD_dc/2" rpm="RPM"/>
  <component id="unb" type="RotatingUnbalance" mass="m_unb" eccentricity="e_unb" rpm="RPM"/>
  <connect from="bha.s1.x" to="wall1.x"/> <connect from="bha.s1.y" to="wall1.y"/>
  <connect from="bha.s2.x" to="wall2.x"/> <connect from="bha.s2.y" to="wall2.y"/>
  <connect from="bha.s3.x" to="wall3.x"/> <connect from="bha.s3.y" to="wall3.y"/>
  <connect from="unb.x" to="bha.s3.x"/> <connect from="unb.y" to="bha.s3.y"/>

  <probe name="u_rig" component="pipe" output="top.displacement"/>
  <probe name="hook_load" component="hoist" output="hook_load_variation"/>
  <probe name="u_above_sub" component="collars" output="bottom.displacement"/>
  <probe name="F_above_sub" component="collars" output="segment8.force"/>
  <probe name="stroke" component="sub" output="stroke"/>
  <probe name="F_sub" component="sub" output="force"/>
  <probe name="F_tool" component="tool" output="force"/>
  <probe name="u_bit" component="bit" output="bit_displacement"/>
  <probe name="F_bit" component="bit" output="cutting_force"/>
  <probe name="r1" component="wall1" output="radial_deflection"/>
  <probe name="r2" component="wall2" output="radial_deflection"/>
  <probe name="r3" component="wall3" output="radial_deflection"/>
  <probe name="Fc1" component="wall1" output="force"/>
  <probe name="Fc2" component="wall2" output="force"/>
  <probe name="Fc3" component="wall3" output="force"/>
  <probe name="x3" component="bha" output="s3.x.displacement"/>
  <probe name="y3" component="bha" output="s3.y.displacement"/>
  <probe name="N_bha" component="bha" output="axial_force"/>
  <probe name="shortening" component="bha" output="shortening"/>

  <simulation t_end="t_run" dt_out="1e-3" integrator="dopri5" accuracy="1e-6" start="static"/>

  <metric name="u_above_sub_rms" value="rms(u_above_sub)" from="T_ss"/>
  <metric name="F_above_sub_amplitude" value="max_abs(F_above_sub)" from="T_ss"/>
  <metric name="u_rig_rms" value="rms(u_rig)" from="T_ss"/>
  <metric name="F_bit_max" value="max(F_bit)" from="T_ss"/>
  <metric name="F_bit_min" value="min(F_bit)" from="T_ss"/>
  <metric name="F_bit_rms" value="rms(F_bit)" from="T_ss"/>
  <metric name="stroke_max" value="max(stroke)" from="T_ss"/>
  <metric name="stroke_min" value="min(stroke)" from="T_ss"/>
  <metric name="r1_max" value="max(r1)" from="T_ss"/>
  <metric name="r2_max" value="max(r2)" from="T_ss"/>
  <metric name="r3_max" value="max(r3)" from="T_ss"/>
  <metric name="Fc3_max" value="max(Fc3)" from="T_ss"/>

  <case name="with_sub"/>
  <case name="without_sub"><set name="K_SUB" value="K_rigid"/></case>
  <!-- The agitator's pulses acting on the pump-open area of a shock tool: the force pair across the
       isolator spring (the ShockSub made rigid, the tool's body given the sub's k and c) -->
  <case name="pumped_sub"><set name="K_SUB" value="K_rigid"/><set name="K_tool" value="5e6"/><set name="C_tool" value="C_sub"/></case>

  <plot name="fig_u_above_sub" y="u_above_sub" cases="all" from="T_ss" to="T_ss + 1"
        title="Axial displacement above the sub"/>
  <plot name="fig_F_above_sub" y="F_above_sub" cases="all" from="T_ss" to="T_ss + 1"
        title="Force above the sub"/>
  <plot name="fig_u_rig" y="u_rig" cases="all" from="T_ss" to="T_ss + 2" title="Axial displacement near the rig floor"/>
  <plot name="fig_F_bit" y="F_bit" cases="all" from="T_ss" to="T_ss + 1"
        title="Cutting force at the bit"/>
  <plot name="fig_stroke" y="stroke" from="T_ss" to="T_ss + 1" title="Shock-sub stroke"/>
  <plot name="fig_radial" y="r1,r2,r3" from="T_ss" title="Radial deflection at the span contact points" hline="c"/>
  <plot name="fig_contact" y="Fc1,Fc2,Fc3" from="T_ss" title="Wall contact force at each span"/>
  <plot name="fig_orbit3" x="x3" y="y3" from="T_ss" title="Orbit at span 3 (19 m)" equal_aspect="true"/>
</model>
