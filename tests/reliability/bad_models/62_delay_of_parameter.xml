<model name="m">
  <parameter name="tau" value="1"/>
  <element id="S" type="Sf" value="-delay(tau, 1)"/>
  <element id="C1" type="C" compliance="1" q0="1"/>
  <element id="j" type="1"/>
  <bond from="S" to="j"/> <bond from="j" to="C1"/>
</model>
