<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="R1" type="R" resistance="1"/>
  <element id="L" type="I" inertance="1"/>
  <bond from="V" to="R1"/>
  <bond from="R1" to="L"/>
</model>
