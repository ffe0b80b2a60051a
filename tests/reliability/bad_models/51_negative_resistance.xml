<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="R1" type="R" resistance="-2"/>
  <bond from="V" to="R1"/>
</model>
