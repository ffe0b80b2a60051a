<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="L" type="I" inertance="1"/>
  <element id="j" type="1"/>
  <element id="k" type="0"/>
  <bond from="V" to="j"/>
  <bond from="j" to="L"/>
  <bond from="j" to="k"/>
</model>
