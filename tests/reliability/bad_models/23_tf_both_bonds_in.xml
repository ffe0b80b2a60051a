<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="T" type="TF" ratio="2"/>
  <element id="L" type="I" inertance="1"/>
  <bond from="V" to="T"/>
  <bond from="L" to="T"/>
</model>
