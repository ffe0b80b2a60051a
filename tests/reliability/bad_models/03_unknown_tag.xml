<model name="m">
  <element id="V" type="Se" value="1"/>
  <elemnt id="L" type="I" inertance="1"/>
</model>
