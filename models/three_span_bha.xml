<!-- Three-span BHA in a vertical 12-1/4 in hole: 8 in x 2-13/16 in steel drill collars (API RP 7G
     collar sizes), near-bit stabilizer at 1 m, string stabilizers at 10 m and 28 m from the bit, top of
     the modelled collars at 28 m taken as pinned (the third stabilizer). WOB 100 kN, mud 1200 kg/m^3.
     Lateral modes: MultiSpanBha (Hermite FE, both planes). Each span has a two-plane RadialContact at
     mid-span (clearance (12.25 - 8)/2 in = 53.975 mm) and span 3 carries a rotating unbalance.
     See docs/studies/multi-span-bha.md. -->
<model name="three_span_bha">
  <parameter name="WOB" value="100e3" unit="N"/>
  <parameter name="RPM" value="60" unit="rev/min"/>
  <parameter name="c" value="0.053975" unit="m"/>
  <parameter name="Kc" value="5e9" unit="N/m^1.5"/>
  <component id="bha" type="MultiSpanBha" section1_length="28" section1_outer_diameter="0.2032"
             section1_inner_diameter="0.0714" youngs_modulus="210e9" density="7850" mud_density="1200"
             stabilizer1_position="1" stabilizer2_position="10" stabilizer3_position="0"
             bit_condition="0" top_condition="0" wob="WOB" elements_per_span="20" modes="8"
             damping_ratio="0.02" planes="2" initial_amplitude="0.01">
    <point name="s1" x="0.5"/>
    <point name="s2" x="5.5"/>
    <point name="s3" x="19"/>
  </component>
  <component id="wall1" type="RadialContact" clearance="c" stiffness="Kc" friction="0.2" collar_radius="0.1016" rpm="RPM"/>
  <component id="wall2" type="RadialContact" clearance="c" stiffness="Kc" friction="0.2" collar_radius="0.1016" rpm="RPM"/>
  <component id="wall3" type="RadialContact" clearance="c" stiffness="Kc" friction="0.2" collar_radius="0.1016" rpm="RPM"/>
  <component id="unb" type="RotatingUnbalance" mass="50" eccentricity="0.01" rpm="RPM"/>
  <connect from="bha.s1.x" to="wall1.x"/> <connect from="bha.s1.y" to="wall1.y"/>
  <connect from="bha.s2.x" to="wall2.x"/> <connect from="bha.s2.y" to="wall2.y"/>
  <connect from="bha.s3.x" to="wall3.x"/> <connect from="bha.s3.y" to="wall3.y"/>
  <connect from="unb.x" to="bha.s3.x"/> <connect from="unb.y" to="bha.s3.y"/>
  <probe name="x3" component="bha" output="s3.x.displacement"/>
  <probe name="y3" component="bha" output="s3.y.displacement"/>
  <probe name="r3" component="bha" output="s3.radial"/>
  <probe name="r2" component="bha" output="s2.radial"/>
  <probe name="F3" component="wall3" output="force"/>
  <probe name="F2" component="wall2" output="force"/>
  <probe name="f1" component="bha" output="frequency1"/>
  <probe name="f2" component="bha" output="frequency2"/>
  <probe name="f3" component="bha" output="frequency3"/>
  <probe name="participation" component="bha" output="participation"/>
  <simulation t_end="20" dt_out="2e-3" integrator="rk-merson" accuracy="1e-7"/>
  <plot name="orbit3" x="x3" y="y3" title="Orbit at mid-span 3 (19 m)" equal_aspect="true"/>
  <plot name="radial" y="r2,r3" title="Radial deflection at mid-spans 2 and 3" hline="c"/>
  <plot name="contact" y="F2,F3" title="Wall contact force"/>
</model>
