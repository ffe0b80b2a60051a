<model name="m">
  <component id="rod" type="AxialRod" length="10" outer_diameter="0.1" segments="1e9"/>
</model>
