<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="T" type="TF" ratio="2"/>
  <element id="L1" type="I" inertance="1"/>
  <element id="L2" type="I" inertance="1"/>
  <bond from="V" to="T"/>
  <bond from="T" to="L1"/>
  <bond from="T" to="L2"/>
</model>
