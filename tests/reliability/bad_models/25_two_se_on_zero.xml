<model name="m">
  <element id="V1" type="Se" value="1"/>
  <element id="V2" type="Se" value="2"/>
  <element id="R1" type="R" resistance="1"/>
  <element id="j" type="0"/>
  <bond from="V1" to="j"/>
  <bond from="V2" to="j"/>
  <bond from="j" to="R1"/>
</model>
