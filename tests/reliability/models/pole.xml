<!-- An effort source with a pole at t = 1: Se = 1/(1-t) drives a mass; p = -ln(1-t) -> inf. -->
<model name="pole">
  <element id="V" type="Se" value="1/(1-t)"/>
  <element id="M" type="I" inertance="1"/>
  <bond from="V" to="M"/>
  <probe name="v" element="M" quantity="flow"/>
  <simulation t_end="2" dt_out="1e-3" integrator="rk-merson" accuracy="1e-6"/>
</model>
