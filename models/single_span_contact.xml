<!-- Single-span contact study (thesis chapter 3): the BHA between the bit and the first
     stabilizer as a pinned-pinned Euler-Bernoulli span under a constant weight on bit, five modes
     in a modal bond graph, a Hertzian wellbore contact at one point, excited by a rotating mass
     unbalance and an initial deflection. Cases below (150 kN) and above (350 kN) the Euler
     buckling load P_cr = pi^2 EI / L^2 = 249 kN. Sources and derivations:
     docs/studies/single-span-contact.md. SI units. -->
<model name="single_span_contact">
  <!-- 8 in x 2-13/16 in steel drill collar (API RP 7G) in a 12-1/4 in hole -->
  <parameter name="D_o" value="8*0.0254" unit="m"/>
  <parameter name="D_i" value="2.8125*0.0254" unit="m"/>
  <parameter name="D_hole" value="12.25*0.0254" unit="m"/>
  <parameter name="E" value="207e9" unit="Pa"/>
  <parameter name="rho" value="7850" unit="kg/m^3"/>
  <parameter name="L" value="26" unit="m" description="bit to first stabilizer"/>
  <parameter name="x_c" value="0.45*L" unit="m" description="contact point: no mode 1..5 has a node there"/>
  <parameter name="WOB" value="150e3" unit="N"/>
  <parameter name="rho_mud" value="1200" unit="kg/m^3"/>
  <parameter name="zeta" value="0.03" unit="1"/>
  <parameter name="N_modes" value="5" unit="1"/>
  <!-- Hertz stiffness: collar (R1 = D_o/2) inside the borehole wall (R2 = D_hole/2), E* from
       steel and sandstone (E = 20 GPa, nu = 0.25): K = 4/3 E* sqrt(R1 R2 / (R2 - R1)) -->
  <parameter name="E_rock" value="20e9" unit="Pa"/>
  <parameter name="E_star" value="1/((1-0.3^2)/E + (1-0.25^2)/E_rock)" unit="Pa"/>
  <parameter name="R_eff" value="(D_o/2)*(D_hole/2)/(D_hole/2 - D_o/2)" unit="m"/>
  <parameter name="K_hertz" value="4/3*E_star*sqrt(R_eff)" unit="N/m^1.5"/>
  <parameter name="clearance" value="(D_hole - D_o)/2" unit="m"/>
  <!-- Excitation: a bent-collar/mass unbalance at 120 rpm and an initial mode-1 deflection and velocity -->
  <parameter name="rpm" value="120" unit="rev/min"/>
  <parameter name="unbalance" value="10" unit="kg"/>
  <parameter name="eccentricity" value="0.05" unit="m"/>
  <parameter name="w0" value="0.03" unit="m"/>
  <parameter name="v0" value="0.15" unit="m/s"/>

  <component id="bha" type="ModalBeamSpan" length="L" youngs_modulus="E" density="rho"
             outer_diameter="D_o" inner_diameter="D_i" axial_load="WOB" modes="N_modes"
             damping_ratio="zeta" mud_density="rho_mud" added_mass_coefficient="1"
             initial_amplitude="w0" initial_velocity_amplitude="v0" initial_mode="1">
    <point name="contact" x="x_c"/>
  </component>
  <component id="wall" type="WellboreContact" clearance="clearance" stiffness="K_hertz" exponent="1.5"/>
  <component id="unb" type="MassImbalance" mass="unbalance" eccentricity="eccentricity" rpm="rpm"/>
  <connect from="bha.contact" to="wall.port"/>
  <connect from="unb.port" to="bha.contact"/>

  <probe name="w_c" component="bha" output="contact.displacement"/>
  <probe name="v_c" component="bha" output="contact.velocity"/>
  <probe name="F_c" component="wall" output="force"/>
  <probe name="penetration" component="wall" output="penetration"/>
  <probe name="in_contact" component="wall" output="in_contact"/>
  <probe name="impacts" component="wall" output="impacts"/>

  <simulation t_end="10" dt_out="1e-3" integrator="dopri5" accuracy="1e-7"/>

  <case name="wob150"><set name="WOB" value="150e3"/></case>
  <case name="wob350"><set name="WOB" value="350e3"/></case>

  <plot name="time_displacement" y="w_c" title="Transverse displacement at the contact point" hline="clearance, -clearance"/>
  <plot name="time_velocity" y="v_c" title="Transverse velocity at the contact point"/>
  <plot name="time_force" y="F_c" title="Contact force at the wellbore"/>
  <plot name="hertz_law" x="penetration" y="F_c" title="Hertzian contact element: force vs penetration" style="points"/>
  <plot name="force_position" x="w_c" y="F_c" title="Contact force vs position of the string" vline="clearance, -clearance" style="points"/>
  <plot name="phase_plane" x="w_c" y="v_c" title="Phase plane at the contact point" vline="clearance, -clearance"/>
  <plot name="phase_planes" x="w_c" y="v_c" cases="all" title="Phase planes below and above buckling" vline="clearance, -clearance"/>
</model>
