<!-- AxialRod with 3000 segments: 6002 states, over the 5000-state dense limit of `modes` (at segments="1e5", the
     parameter maximum, the matrices would be 320 GB each; that case is refused the same way). -->
<model name="m">
  <component id="rod" type="AxialRod" length="1000" outer_diameter="0.127" inner_diameter="0.108"
             youngs_modulus="2.1e11" density="7850" segments="3000"/>
</model>
