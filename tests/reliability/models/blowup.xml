<!-- A softening spring that runs away: p' = -k q^3 with k < 0 explodes in finite time (about
     t = 1.4e-3 s for k = -1e6, q0 = 1). With k > 0 it is a harmless hardening oscillator. -->
<model name="blowup">
  <parameter name="k" value="-1e6"/>
  <element id="C1" type="C" effort="k*q^3" q0="1"/>
  <element id="M" type="I" inertance="1"/>
  <element id="j" type="1"/>
  <bond from="j" to="C1"/>
  <bond from="j" to="M"/>
  <probe name="q" element="C1" quantity="state"/>
  <probe name="v" element="M" quantity="flow"/>
  <simulation t_end="0.01" dt_out="1e-5" integrator="rk-merson" accuracy="1e-6"/>
</model>
