<model name="m">
  <parameter name="a" value="1"/>
  <parameter name="a" value="2"/>
</model>
