<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="I1" type="I" inertance="1"/>
  <element id="I2" type="I" inertance="2"/>
  <element id="j" type="1"/>
  <bond from="V" to="j"/>
  <bond from="j" to="I1"/>
  <bond from="j" to="I2"/>
</model>
