<!-- Series RLC circuit driven by a step voltage: the engine's smallest complete example.
     omega_n = 1/sqrt(L C) = 1.414 rad/s, zeta = (R/2) sqrt(C/L) = 0.707 with the values below. -->
<model name="rlc">
  <parameter name="R" value="2.0" unit="ohm"/>
  <parameter name="L" value="1.0" unit="H"/>
  <parameter name="Cap" value="0.5" unit="F"/>
  <element id="V"  type="Se" value="1.0"/>
  <element id="L"  type="I"  inertance="L" p0="0"/>
  <element id="C1" type="C"  compliance="Cap" q0="0"/>
  <element id="R1" type="R"  resistance="R"/>
  <element id="j"  type="1"/>
  <bond from="V" to="j"/>  <bond from="j" to="L"/>  <bond from="j" to="C1"/>  <bond from="j" to="R1"/>
  <probe name="q" element="C1" quantity="state" unit="C"/>
  <probe name="i" element="L" quantity="flow" unit="A"/>
  <probe name="P_R" element="R1" quantity="power" unit="W"/>
  <simulation t_end="10" dt_out="0.01" integrator="rk-merson" accuracy="1e-8"/>
  <plot name="charge" y="q" title="Capacitor charge"/>
</model>
