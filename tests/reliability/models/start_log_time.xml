<!-- An effort source ln(t): -inf at t = 0, so the run cannot start. -->
<model name="start_log_time">
  <element id="V" type="Se" value="ln(t)"/>
  <element id="M" type="I" inertance="1"/>
  <element id="j" type="1"/>
  <bond from="V" to="j"/>
  <bond from="j" to="M"/>
  <probe name="v" element="M" quantity="flow"/>
  <simulation t_end="1" dt_out="0.01" integrator="rk-merson" accuracy="1e-6"/>
</model>
