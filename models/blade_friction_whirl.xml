<!-- Blade friction on a contact stabilizer drives backward whirl (docs/studies/bha-layouts.md,
     "Blade friction"): a 20 m string of 8 in collars pinned at the bit and the top, an under-gauge
     contact stabilizer at mid-span (0.28 m blades in a 0.3 m hole: 10 mm gauge clearance, linear
     wall 1e8 N/m), turning at 100 rpm counter-clockwise. It starts 0.5 mm into the wall, whirling
     backward at 0.5 m/s. Case no_friction: the wall only holds it on the circle and the modal
     damping lets the whirl fade; case friction (mu = 0.3): the blades' sliding on the wall pushes
     the whirl further backward. -->
<model name="blade_friction_whirl">
  <parameter name="MU" value="0.3"/>
  <component id="bha" type="Bha" planes="2" modes="3" element_length="0.5" include_weight="0"
             hole_diameter="0.3" damping_ratio="0.02" contact_stiffness="1e8" rpm="100"
             initial_amplitude="0.0105" initial_velocity_y="-0.5">
    <section length="10" outer_diameter="8 in" inner_diameter="2-13/16 in"/>
    <stabilizer name="stab" blade_diameter="0.28" pinned="false" friction="MU"/>
    <section length="10" outer_diameter="8 in" inner_diameter="2-13/16 in"/>
  </component>
  <probe name="x" component="bha" output="stab.x.displacement"/>
  <probe name="y" component="bha" output="stab.y.displacement"/>
  <probe name="r" component="bha" output="stab.radial"/>
  <probe name="side_force" component="bha" output="stab.side_force"/>
  <case name="no_friction"><set name="MU" value="0"/></case>
  <case name="friction"><set name="MU" value="0.3"/></case>
  <plot name="side_force" y="side_force" cases="all" title="stabilizer side force at 100 rpm"/>
  <plot name="radial" y="r" cases="all" hline="0.01" title="stabilizer radial deflection (gauge clearance 10 mm)"/>
  <simulation t_end="2" dt_out="1e-3"/>
</model>
