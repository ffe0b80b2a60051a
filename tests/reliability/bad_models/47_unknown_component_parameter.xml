<model name="m">
  <component id="rod" type="AxialRod" length="10" outer_diameter="0.1" outer_diam="0.2"/>
</model>
