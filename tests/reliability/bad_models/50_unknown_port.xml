<model name="m">
  <component id="sub" type="ShockSub" stiffness="1e6"/>
  <element id="V" type="Se" value="1"/>
  <connect from="V" to="sub.middle"/>
</model>
