<model name="m">
  <parameter name="a" value="2"/>
  <element id="V" type="Se" value="1"/>
  <element id="C1" type="C" effort="a*q^^2"/>
  <element id="j" type="0"/>
  <bond from="V" to="C1"/>
</model>
