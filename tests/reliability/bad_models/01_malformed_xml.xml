<model name="m">
  <parameter name="a" value="1"/>
  <element id="V" type="Se" value="1"
  <element id="j" type="1"/>
</model>
