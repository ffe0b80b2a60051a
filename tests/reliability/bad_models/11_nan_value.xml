<model name="m">
  <element id="V" type="Se" value="nan"/>
  <element id="L" type="I" inertance="1"/>
  <bond from="V" to="L"/>
</model>
