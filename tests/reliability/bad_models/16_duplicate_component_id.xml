<model name="m">
  <component id="sub" type="ShockSub" stiffness="1e6"/>
  <component id="sub" type="ShockSub" stiffness="2e6"/>
</model>
