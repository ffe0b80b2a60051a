<model name="m">
  <parameter name="L" value="1"/>
  <element id="V" type="Se" value="1"/>
  <element id="I1" type="I" inertance="L"/>
  <bond from="V" to="I1"/>
</model>
