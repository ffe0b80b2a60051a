<model name="m">
  <element id="V" type="Se" value="1"/>
  <element type="I" inertance="1"/>
</model>
