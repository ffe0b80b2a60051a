<!-- A Bha with a bad parameter and a wall contact connected to it: the Bha's error alone, not the
     contact's unconnected ports; the bad element further down is still reported. -->
<model name="failed_component_peers">
  <component id="bha" type="Bha" wob="100e3" modes="0" planes="2" element_length="0.5">
    <bit diameter="12-1/4 in" condition="pinned"/>
    <section name="collar" length="10" outer_diameter="8 in" inner_diameter="0.0714"/>
    <top condition="pinned"/>
    <point name="s1" x="5"/>
  </component>
  <component id="wall" type="RadialContact" clearance="0.05" stiffness="5e9" collar_radius="0.1016"/>
  <connect from="bha.s1.x" to="wall.x"/>
  <connect from="bha.s1.y" to="wall.y"/>
  <element id="k" type="C" compliance="-1"/>
</model>
