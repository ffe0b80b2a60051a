<!-- models/stick_slip.xml with the BHA as 200 m of 6-3/4 x 2-13/16 in collars (a TorsionalRod of nseg
     segments) instead of one 130 kg m^2 inertia, the Stribeck bit torque on the collars' bottom node.
     After the first break-out the bit does not stick again: it rings at the local mode of the end
     node (15.3 Hz with nseg = 4, 29.3 Hz with nseg = 8), which the friction law's velocity-weakening
     slope at low speed (2.9e3 N m s/rad, above the collars' impedance 2.1e3 N m s/rad) drives.
     See docs/studies/stick-slip.md, "Collars as a TorsionalRod: the chatter". -->
<model name="stick_slip_collars">
  <parameter name="nseg" value="8" unit="1" description="segments of the collars' TorsionalRod"/>
  <parameter name="rpm" value="60" unit="rpm" description="top-drive speed setpoint"/>
  <parameter name="soft" value="0" unit="1" description="1 = soft-torque tuning of the top drive"/>
  <parameter name="WOB" value="100e3" unit="N" description="weight on bit"/>
  <parameter name="R_b" value="0.108" unit="m" description="bit radius (8-1/2 in PDC bit)"/>
  <parameter name="mu_s" value="0.8" unit="1" description="static bit friction coefficient"/>
  <parameter name="mu_c" value="0.5" unit="1" description="Coulomb (kinetic) bit friction coefficient"/>
  <parameter name="gamma" value="0.9" unit="1" description="Stribeck decay rate"/>
  <parameter name="nu_f" value="1" unit="rad/s" description="Stribeck velocity scale"/>
  <parameter name="c_b" value="50" unit="N*m*s/rad" description="viscous bit damping"/>
  <parameter name="c_pipe" value="0.05" unit="N*m*s/rad/m" description="viscous mud torque per pipe length"/>
  <component id="td" type="TopDrive" inertia="500" kp="3000" ki="1500" rpm="rpm" ramp_time="5"
             soft_impedance="soft ? 296.5 : 0" soft_frequency="0.2"/>
  <component id="pipe" type="TorsionalRod" length="2500" outer_diameter="0.127" inner_diameter="0.1086"
             segments="40" damping_per_length="c_pipe"/>
  <element id="bit" type="1"/>
  
  <component id="collars" type="TorsionalRod" length="200" outer_diameter="0.1715" inner_diameter="0.0714" segments="nseg" damping_per_length="c_pipe"/>
  <element id="rock" type="R"
           effort="c_b * f + WOB * R_b * (mu_c + (mu_s - mu_c) * exp(-gamma * abs(f) / nu_f)) * sign(f)"/>
  <connect from="td.string" to="pipe.top"/>
  <connect from="pipe.bottom" to="collars.top"/>
  <connect from="collars.bottom" to="bit"/>
  
  <bond from="bit" to="rock"/>
  <probe name="surface_speed" component="td" output="angular_velocity"/>
  <probe name="bit_speed" element="bit" quantity="flow" unit="rad/s"/>
  <probe name="torque_on_bit" element="rock" quantity="effort" unit="N*m"/>
  <simulation t_end="60" dt_out="0.01"/>
  <plot name="speeds" y="surface_speed,bit_speed" title="Surface and bit speed"/>
  <plot name="torque_on_bit" y="torque_on_bit" title="Torque on bit"/>
  <metric name="bit_speed_mean" value="mean(bit_speed)" from="30"/>
  <metric name="severity" value="stick_slip_severity(bit_speed)" from="30"/>
</model>
