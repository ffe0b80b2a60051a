<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="L" type="I" inertance="1e999"/>
  <bond from="V" to="L"/>
</model>
