<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="L" type="Q" inertance="1"/>
  <bond from="V" to="L"/>
</model>
