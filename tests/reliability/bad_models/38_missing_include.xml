<model name="m">
  <element id="V" type="Se" value="1"/>
  <component id="sub" type="model" file="no_such_submodel.xml"/>
</model>
