<model name="m">
  <element id="Sf1" type="Sf" value="1"/>
  <element id="C1" type="C" effort="kk*q"/>
  <bond from="Sf1" to="C1"/>
</model>
