<!-- A long axial rod with N lumped segments (2N+1 states): big enough that build, compile,
     linearisation and the eigen-analysis take seconds, for the cancellation tests. -->
<model name="large_rod">
  <parameter name="N" value="2000"/>
  <component id="rod" type="AxialRod" length="1000" outer_diameter="0.127" inner_diameter="0.108"
             youngs_modulus="2.1e11" density="7850" segments="N"/>
  <simulation t_end="0.01" dt_out="0.001"/>
</model>
