<!-- Axial-torsional-lateral coupling in one file (docs/studies/coupled-torsion.md): a PI top drive turns
     1000 m of 5 in drill pipe (TorsionalRod) down to a BHA rotation (a plain 1-junction with the collars'
     polar inertia and the bit torque). The BHA's lateral motion is the three-span Bha of
     models/three_span_bha.xml (8 in collars in a 12-1/4 in hole, two planes); its three wall contacts and
     its rotating unbalance are coupled to that rotation through their spin ports: the contacts' wall
     friction slides at r_c Omega_bit + whirl and its torque loads the string, the unbalance turns at the
     actual bit speed. Cases: nominal (no wall contact), whirl (the BHA starts deflected 50 mm with a
     0.6 m/s whirl velocity and reaches the wall). -->
<model name="coupled_whirl_torsion">
  <parameter name="rpm" value="60" unit="rpm" description="top-drive speed setpoint"/>
  <parameter name="WOB" value="100e3" unit="N" description="weight on bit"/>
  <parameter name="R_b" value="0.1556" unit="m" description="bit radius (12-1/4 in)"/>
  <parameter name="mu_b" value="0.3" unit="1" description="bit torque coefficient: TOB = mu_b WOB R_b while turning"/>
  <parameter name="c_b" value="50" unit="N*m*s/rad" description="viscous bit damping"/>
  <parameter name="J_bha" value="36" unit="kg*m^2" description="polar inertia of the 28 m of 8 in collars"/>
  <parameter name="mu_w" value="0.3" unit="1" description="wall friction coefficient of the contacts"/>
  <parameter name="c" value="0.053975" unit="m" description="radial clearance (12.25 - 8)/2 in"/>
  <parameter name="Kc" value="5e9" unit="N/m^1.5" description="Hertz contact stiffness"/>
  <parameter name="NM" value="4" unit="1" description="lateral modes kept per plane"/>
  <parameter name="A0" value="0.01" unit="m" description="initial mode-1 deflection in x"/>
  <parameter name="V0" value="0" unit="m/s" description="initial mode-1 velocity in y"/>
  <parameter name="side" value="0" unit="N"
             description="side force on span 3 toward the low side (-x): its buoyed weight in an inclined hole"/>
  <component id="td" type="TopDrive" inertia="500" kp="3000" ki="1500" rpm="rpm" ramp_time="5"/>
  <component id="pipe" type="TorsionalRod" length="1000" outer_diameter="0.127" inner_diameter="0.1086"
             segments="20" damping_per_length="0.05"/>
  <element id="bha_rot" type="1"/>
  <element id="bha_J" type="I" inertance="J_bha"/>
  <element id="bit" type="R" effort="c_b * f + mu_b * WOB * R_b * tanh(f / 0.5)"/>
  <bond from="bha_rot" to="bha_J"/>
  <bond from="bha_rot" to="bit"/>
  <connect from="td.string" to="pipe.top"/>
  <connect from="pipe.bottom" to="bha_rot"/>
  <component id="bha" type="Bha" wob="WOB" mud_density="1200" modes="NM" damping_ratio="0.02" planes="2"
             torque="mu_b * WOB * R_b" initial_amplitude="A0" initial_velocity_y="V0" element_length="0.5">
    <bit diameter="12-1/4 in" condition="pinned"/>
    <section name="collar_1" length="1" outer_diameter="8 in" inner_diameter="0.0714"/>
    <stabilizer name="near_bit"/>
    <section name="collar_2" length="9" outer_diameter="8 in" inner_diameter="0.0714"/>
    <stabilizer name="string_1"/>
    <section name="collar_3" length="18" outer_diameter="8 in" inner_diameter="0.0714"/>
    <top condition="pinned"/>
    <point name="s1" x="0.5"/>
    <point name="s2" x="5.5"/>
    <point name="s3" x="19"/>
  </component>
  <component id="wall1" type="RadialContact" clearance="c" stiffness="Kc" friction="mu_w" collar_radius="0.1016"/>
  <component id="wall2" type="RadialContact" clearance="c" stiffness="Kc" friction="mu_w" collar_radius="0.1016"/>
  <component id="wall3" type="RadialContact" clearance="c" stiffness="Kc" friction="mu_w" collar_radius="0.1016"/>
  <component id="unb" type="RotatingUnbalance" mass="50" eccentricity="0.01"/>
  <connect from="bha.s1.x" to="wall1.x"/> <connect from="bha.s1.y" to="wall1.y"/>
  <connect from="bha.s2.x" to="wall2.x"/> <connect from="bha.s2.y" to="wall2.y"/>
  <connect from="bha.s3.x" to="wall3.x"/> <connect from="bha.s3.y" to="wall3.y"/>
  <connect from="unb.x" to="bha.s3.x"/> <connect from="unb.y" to="bha.s3.y"/>
  <element id="low_side" type="Se" value="-side"/>
  <connect from="low_side" to="bha.s3.x"/>
  <connect from="bha_rot" to="wall1.spin"/>
  <connect from="bha_rot" to="wall2.spin"/>
  <connect from="bha_rot" to="wall3.spin"/>
  <connect from="bha_rot" to="unb.spin"/>
  <probe name="surface_rpm" component="td" output="rpm"/>
  <probe name="motor_torque" component="td" output="motor_torque"/>
  <probe name="bit_rpm" component="pipe" output="bottom.rpm"/>
  <probe name="torque_on_bit" element="bit" quantity="effort" unit="N*m"/>
  <probe name="wall_torque1" component="wall1" output="friction_torque"/>
  <probe name="wall_torque2" component="wall2" output="friction_torque"/>
  <probe name="wall_torque3" component="wall3" output="friction_torque"/>
  <probe name="F1" component="wall1" output="force"/>
  <probe name="F2" component="wall2" output="force"/>
  <probe name="F3" component="wall3" output="force"/>
  <probe name="x3" component="bha" output="s3.x.displacement"/>
  <probe name="y3" component="bha" output="s3.y.displacement"/>
  <probe name="r3" component="bha" output="s3.radial"/>
  <probe name="unbalance_torque" component="unb" output="torque"/>
  <simulation t_end="20" dt_out="2e-3" integrator="rk-merson" accuracy="1e-7"/>
  <case name="nominal"/>
  <case name="whirl"><set name="A0" value="0.05"/><set name="V0" value="0.6"/></case>
  <case name="deviated"><set name="side" value="16.7e3"/></case>
  <plot name="speeds" y="surface_rpm,bit_rpm" title="Surface and bit speed"/>
  <plot name="wall_torque" y="wall_torque1,wall_torque2,wall_torque3" title="Wall-friction torque of the contacts"/>
  <plot name="torques" y="motor_torque,torque_on_bit" title="Top-drive motor torque and torque on bit"/>
  <plot name="contact" y="F1,F2,F3" title="Wall contact force"/>
  <plot name="orbit3" x="x3" y="y3" title="Orbit at span 3 (19 m)" equal_aspect="true"/>
  <plot name="radial3" y="r3" title="Radial deflection at span 3" hline="c"/>
</model>
