<model name="m">
  <parameter name="m1" value="-3"/>
  <element id="V" type="Se" value="1"/>
  <element id="I1" type="I" inertance="m1"/>
  <bond from="V" to="I1"/>
</model>
