<!-- A huge initial charge on a stiff spring: effort q/C = 1e200 / 1e-200 overflows to inf at t = 0. -->
<model name="start_huge_state">
  <element id="C1" type="C" compliance="1e-200" q0="1e200"/>
  <element id="M" type="I" inertance="1"/>
  <element id="j" type="1"/>
  <bond from="j" to="C1"/>
  <bond from="j" to="M"/>
  <probe name="q" element="C1" quantity="state"/>
  <simulation t_end="1" dt_out="0.01" integrator="rk-merson" accuracy="1e-6"/>
</model>
