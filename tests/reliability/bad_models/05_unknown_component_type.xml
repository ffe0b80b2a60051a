<model name="m">
  <component id="rod" type="AxialRood" length="10" outer_diameter="0.1"/>
</model>
