<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="L" type="I" inertance="one"/>
  <bond from="V" to="L"/>
</model>
