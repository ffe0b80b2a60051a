<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="R1" type="R" effort="f^3"/>
  <element id="R2" type="R" flow="e^3"/>
  <element id="j" type="1"/>
  <element id="k" type="0"/>
  <bond from="V" to="j"/>
  <bond from="j" to="R1"/>
  <bond from="j" to="k"/>
  <bond from="k" to="R2"/>
</model>
