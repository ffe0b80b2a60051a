<!-- Axial-torsional drilling with the Richard-Germay-Detournay bit law (docs/studies/stick-slip.md,
     "Depth-of-cut bit"): a top drive under PI speed control turns 2500 m of 5 in drill pipe over
     200 m of 6-3/4 in collars (130 kg m^2 lumped at the bit); axially the same string hangs from the
     hoisting system, whose line is paid out at the steady rate of penetration, and the collars push
     on an 8-1/2 in PDC bit with four blades. The depth of cut d = n (U(t) - U(t - tau)) over one
     blade passage ties WOB to TOB; the bit can stick in rotation (omega = 0) and axially (U' = 0, the
     wearflats hold it) at once: the engine slides on the intersection of both switching surfaces
     (docs/integrators.md). -->
<model name="bit_bounce_rgd">
  <parameter name="rpm" value="60" unit="rpm" description="top-drive speed setpoint"/>
  <parameter name="WOB" value="100e3" unit="N" description="static weight on bit (buoyed collar weight minus the hook's share)"/>
  <parameter name="soft" value="0" unit="1" description="1 = soft-torque tuning of the top drive"/>
  <parameter name="a" value="0.108" unit="m" description="bit radius (8-1/2 in PDC bit)"/>
  <parameter name="eps" value="150e6" unit="Pa" description="intrinsic specific energy of the rock"/>
  <parameter name="zeta" value="0.6" unit="1" description="cutting WOB / (2/a x cutting TOB)"/>
  <parameter name="sigma_l" value="2e5" unit="N/m" description="wearflat contact stress x total wearflat length (0 = sharp bit)"/>
  <parameter name="mu" value="0.6" unit="1" description="wearflat friction coefficient"/>
  <parameter name="J_bha" value="130" unit="kg*m^2" description="collars' polar inertia lumped at the bit"/>
  <parameter name="c_pipe" value="0.05" unit="N*m*s/rad/m" description="viscous mud torque per pipe length"/>
  <parameter name="c_axial" value="20" unit="N*s/m^2" description="axial mud damping per length"/>
  <!-- Steady drilling at the setpoint: d0 = (WOB - a sigma_l) / (a zeta eps) per revolution, V0 = d0 rpm / 60. -->
  <parameter name="feed" value="(WOB - a*sigma_l) / (a*zeta*eps) * rpm / 60" unit="m/s"
             description="rate the driller pays out line (the steady rate of penetration at WOB and rpm)"/>
  <component id="td" type="TopDrive" inertia="500" kp="3000" ki="1500" rpm="rpm" ramp_time="5"
             soft_impedance="soft ? 296.5 : 0" soft_frequency="0.2"/>
  <component id="pipe" type="TorsionalRod" length="2500" outer_diameter="0.127" inner_diameter="0.1086"
             segments="40" damping_per_length="c_pipe"/>
  <element id="bit" type="1"/>
  <element id="bha" type="I" inertance="J_bha"/>
  <component id="hoist" type="HoistingSpring" stiffness="1e8" damping="1e5" feed_rate="feed"/>
  <component id="pipe_axial" type="AxialRod" length="2500" outer_diameter="0.127" inner_diameter="0.1086"
             segments="20" damping_per_length="c_axial"/>
  <component id="collars_axial" type="AxialRod" length="200" outer_diameter="0.1715" inner_diameter="0.0714"
             segments="5" damping_per_length="c_axial" bottom_end="0"/>
  <element id="bit_axial" type="1"/>
  <element id="weight" type="Se" value="WOB"/>
  <component id="dob" type="DepthOfCutBit" bit_radius="a" blades="4" intrinsic_energy="eps" cutting_ratio="zeta"
             wearflat="sigma_l" friction="mu" geometry="1"/>
  <connect from="td.string" to="pipe.top"/>
  <connect from="pipe.bottom" to="bit"/>
  <bond from="bit" to="bha"/>
  <connect from="dob.rotation" to="bit"/>
  <connect from="hoist.port" to="pipe_axial.top"/>
  <connect from="pipe_axial.bottom" to="collars_axial.top"/>
  <connect from="collars_axial.bottom" to="bit_axial"/>
  <bond from="weight" to="bit_axial"/>
  <connect from="dob.axial" to="bit_axial"/>
  <probe name="surface_speed" component="td" output="angular_velocity"/>
  <probe name="bit_speed" component="dob" output="bit_speed"/>
  <probe name="weight_on_bit" component="dob" output="weight_on_bit"/>
  <probe name="torque_on_bit" component="dob" output="torque_on_bit"/>
  <probe name="depth_of_cut" component="dob" output="depth_of_cut"/>
  <probe name="rate_of_penetration" component="dob" output="rate_of_penetration"/>
  <probe name="in_contact" component="dob" output="in_contact"/>
  <simulation t_end="40" dt_out="0.005"/>
  <plot name="speeds" y="surface_speed,bit_speed" title="Surface and bit speed"/>
  <plot name="weight_on_bit" y="weight_on_bit" title="Weight on bit"/>
  <plot name="torque_on_bit" y="torque_on_bit" title="Torque on bit"/>
  <plot name="depth_of_cut" y="depth_of_cut" title="Depth of cut per revolution"/>
  <metric name="severity" value="stick_slip_severity(bit_speed)" from="20"/>
  <metric name="bit_speed_mean" value="mean(bit_speed)" from="20"/>
  <metric name="lift_offs" value="count_falling(in_contact)" from="20"/>
  <metric name="time_off_bottom" value="time_nonpositive(in_contact)" from="20"/>
  <metric name="wob_max" value="max(weight_on_bit)" from="20"/>
  <metric name="rop_mean" value="mean(rate_of_penetration)" from="20"/>
</model>
