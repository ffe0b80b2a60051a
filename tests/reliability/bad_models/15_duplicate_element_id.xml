<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="j" type="1"/>
  <element id="V" type="I" inertance="1"/>
  <bond from="V" to="j"/>
</model>
