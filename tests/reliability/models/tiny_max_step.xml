<!-- max_step = 1e-300 would force 1e300 steps (Simbody aborted on it, odeint never finished). -->
<model name="tiny_max_step">
  <element id="C1" type="C" compliance="1" q0="1"/>
  <element id="M" type="I" inertance="1"/>
  <element id="j" type="1"/>
  <bond from="j" to="C1"/>
  <bond from="j" to="M"/>
  <probe name="q" element="C1" quantity="state"/>
  <simulation t_end="1" dt_out="0.01" integrator="rk-merson" accuracy="1e-6" max_step="1e-300"/>
</model>
