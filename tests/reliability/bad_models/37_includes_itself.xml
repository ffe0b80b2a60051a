<model name="m">
  <element id="V" type="Se" value="1"/>
  <component id="me" type="model" file="37_includes_itself.xml"/>
</model>
