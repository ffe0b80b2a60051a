<model name="m">
  <element id="F1" type="Sf" value="1"/>
  <element id="F2" type="Sf" value="2"/>
  <element id="R1" type="R" resistance="1"/>
  <element id="j" type="1"/>
  <bond from="F1" to="j"/>
  <bond from="F2" to="j"/>
  <bond from="j" to="R1"/>
</model>
