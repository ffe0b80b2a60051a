<!-- A lightly damped oscillator run for a long time: used to interrupt a run with SIGINT. -->
<model name="long">
  <element id="V" type="Se" value="sin(3*t)"/>
  <element id="L" type="I" inertance="1"/>
  <element id="C1" type="C" compliance="0.5"/>
  <element id="R1" type="R" resistance="0.01"/>
  <element id="j" type="1"/>
  <bond from="V" to="j"/> <bond from="j" to="L"/> <bond from="j" to="C1"/> <bond from="j" to="R1"/>
  <probe name="q" element="C1" quantity="state"/>
  <simulation t_end="1e6" dt_out="0.01" integrator="rk-merson" accuracy="1e-8"/>
</model>
