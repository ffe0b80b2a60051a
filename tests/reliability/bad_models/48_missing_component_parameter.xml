<model name="m">
  <component id="rod" type="AxialRod" length="10"/>
</model>
