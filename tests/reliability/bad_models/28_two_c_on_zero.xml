<model name="m">
  <element id="F" type="Sf" value="1"/>
  <element id="C1" type="C" compliance="1"/>
  <element id="C2" type="C" compliance="2"/>
  <element id="j" type="0"/>
  <bond from="F" to="j"/>
  <bond from="j" to="C1"/>
  <bond from="j" to="C2"/>
</model>
