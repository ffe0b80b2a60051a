<model name="m">
  <parameter name="a" value="1"/>
  <element id="V" type="Se" value="a"/>
  <element id="L" type="I" inertance="1"/>
  <bond from="V" to="L"/>
  <case name="c1"><set name="a" value="2"/></case>
  <case name="c1"><set name="a" value="3"/></case>
</model>
