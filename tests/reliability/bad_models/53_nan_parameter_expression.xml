<model name="m">
  <parameter name="a" value="sqrt(-1)"/>
  <element id="V" type="Se" value="1"/>
  <element id="L" type="I" inertance="1"/>
  <bond from="V" to="L"/>
</model>
