<!-- Single-span contact study (thesis chapter 3): the BHA between the bit and the first
     stabilizer as a pinned-pinned Euler-Bernoulli span under a constant weight on bit, five modes
     in a modal bond graph, a Hertzian wellbore contact at one point, excited by the rotating mass
     unbalance of a slightly bowed collar string (100 rpm) and released from an initial deflection. Cases below (150 kN) and above (350 kN) the Euler
     buckling load P_cr = pi^2 EI / L^2 = 249 kN. Sources and derivations:
     docs/studies/single-span-contact.md. SI units. -->
<model name="single_span_contact">
  <!-- 8 in x 2-13/16 in steel drill collar (API RP 7G) in a 12-1/4 in hole -->
  <parameter name="D_o" value="8*0.0254" unit="m"/>
  <parameter name="D_i" value="2.8125*0.0254" unit="m"/>
  <parameter name="D_hole" value="12.25*0.0254" unit="m"/>
  <parameter name="E" value="207e9" unit="Pa"/>
  <parameter name="rho" value="7850" unit="kg/m^3"/>
  <parameter name="L" value="26" unit="m" description="bit to first stabilizer"/>
  <parameter name="x_c" value="0.45*L" unit="m" description="contact point: no mode 1..5 has a node there"/>
  <parameter name="WOB" value="150e3" unit="N"/>
  <parameter name="rho_mud" value="1200" unit="kg/m^3"/>
  <parameter name="zeta" value="0.03" unit="1"/>
  <parameter name="N_modes" value="5" unit="1"/>
  <!-- Hertz stiffness: collar (R1 = D_o/2) inside the borehole wall (R2 = D_hole/2), E* from
       steel and sandstone (E = 20 GPa, nu = 0.25): K = 4/3 E* sqrt(R1 R2 / (R2 - R1)) -->
  <parameter name="E_rock" value="20e9" unit="Pa"/>
  <parameter name="E_star" value="1/((1-0.3^2)/E + (1-0.25^2)/E_rock)" unit="Pa"/>
  <parameter name="R_eff" value="(D_o/2)*(D_hole/2)/(D_hole/2 - D_o/2)" unit="m"/>
  <parameter name="K_hertz" value="4/3*E_star*sqrt(R_eff)" unit="N/m^1.5"/>
  <parameter name="clearance" value="(D_hole - D_o)/2" unit="m"/>
  <parameter name="P_cr" value="pi^2*E*pi*(D_o^4 - D_i^4)/64/L^2" unit="N" description="Euler load of the pinned span (reference lines)"/>
  <!-- Excitation: the collar string rotates at 100 rpm (thesis range 50-200 rpm; between modes 1
       and 2 at every WOB of the 0..1.6 P_cr sweep, so no resonance is crossed) with a permanent
       mid-span bow b. The bow's centrifugal load mu_s Omega^2 b sin(pi x/L) drives mode 1 with
       m_1s Omega^2 b (m_1s = mu_s L/2, steel only: the annulus mud does not rotate with the bow);
       the point unbalance at x_c with m_e = m_1s/phi_1(x_c), e = b gives mode 1 the same force. -->
  <parameter name="rpm" value="100" unit="rev/min"/>
  <parameter name="bow" value="0.005" unit="m" description="mid-span bow of the collar string, L/5200"/>
  <parameter name="mu_steel" value="rho*pi*(D_o^2 - D_i^2)/4" unit="kg/m"/>
  <parameter name="unbalance" value="mu_steel*L/2/sin(pi*x_c/L)" unit="kg"/>
  <parameter name="eccentricity" value="bow" unit="m"/>
  <parameter name="T_forcing" value="60/rpm" unit="s" description="forcing period: Poincare sampling"/>
  <!-- Release from a mode-1 deflection (thesis Figs 3.6/3.8); the steady state is taken after
       T_ss = 30 s, 3.3 e-folding times 1/(zeta omega_10) = 9.0 s of mode 1. -->
  <parameter name="w0" value="0.03" unit="m"/>
  <parameter name="v0" value="0.15" unit="m/s"/>
  <parameter name="t_run" value="90" unit="s"/>
  <parameter name="T_ss" value="30" unit="s" description="start of the steady-state window"/>

  <component id="bha" type="ModalBeamSpan" length="L" youngs_modulus="E" density="rho"
             outer_diameter="D_o" inner_diameter="D_i" axial_load="WOB" modes="N_modes"
             damping_ratio="zeta" mud_density="rho_mud" added_mass_coefficient="1"
             initial_amplitude="w0" initial_velocity_amplitude="v0" initial_mode="1">
    <point name="contact" x="x_c"/>
  </component>
  <component id="wall" type="WellboreContact" clearance="clearance" stiffness="K_hertz" exponent="1.5"/>
  <component id="unb" type="MassImbalance" mass="unbalance" eccentricity="eccentricity" rpm="rpm"/>
  <connect from="bha.contact" to="wall.port"/>
  <connect from="unb.port" to="bha.contact"/>

  <probe name="w_c" component="bha" output="contact.displacement"/>
  <probe name="v_c" component="bha" output="contact.velocity"/>
  <probe name="F_c" component="wall" output="force"/>
  <probe name="penetration" component="wall" output="penetration"/>
  <probe name="in_contact" component="wall" output="in_contact"/>
  <probe name="impacts" component="wall" output="impacts"/>

  <simulation t_end="t_run" dt_out="1e-3" integrator="dopri5" accuracy="1e-7"/>

  <!-- Steady state (t >= T_ss): written to <case>/metrics.csv and metrics.csv -->
  <metric name="impacts" value="count_rising(in_contact)" from="T_ss"/>
  <metric name="impacts_per_second" value="rate_rising(in_contact)" from="T_ss"/>
  <metric name="peak_force" value="max_abs(F_c)" from="T_ss"/>
  <metric name="rms_force" value="rms(F_c)" from="T_ss"/>
  <metric name="contact_fraction" value="fraction_positive(in_contact)" from="T_ss"/>
  <metric name="max_w" value="max(w_c)" from="T_ss"/>
  <metric name="min_w" value="min(w_c)" from="T_ss"/>
  <metric name="w_amplitude_late" value="max_abs(w_c)" from="2*T_ss" description="forced amplitude once the release has decayed"/>
  <!-- The whole run, transient included -->
  <metric name="impacts_all" value="count_rising(in_contact)"/>
  <metric name="peak_force_all" value="max_abs(F_c)"/>

  <case name="wob150"><set name="WOB" value="150e3"/></case>
  <case name="wob350"><set name="WOB" value="350e3"/></case>

  <plot name="time_displacement" y="w_c" title="Transverse displacement at the contact point" hline="clearance, -clearance"/>
  <plot name="time_velocity" y="v_c" title="Transverse velocity at the contact point"/>
  <plot name="time_force" y="F_c" title="Contact force at the wellbore"/>
  <plot name="hertz_law" to="10" x="penetration" y="F_c" title="Hertzian contact element: force vs penetration" style="points"/>
  <plot name="force_position" to="10" x="w_c" y="F_c" title="Contact force vs position of the string" vline="clearance, -clearance" style="points"/>
  <plot name="phase_plane" x="w_c" y="v_c" title="Phase plane at the contact point" vline="clearance, -clearance"/>
  <plot name="phase_planes" x="w_c" y="v_c" cases="all" title="Phase planes below and above buckling" vline="clearance, -clearance"/>
  <plot name="steady_time_displacement" y="w_c" from="T_ss" to="T_ss + 10" title="Steady-state displacement" hline="clearance, -clearance"/>
  <plot name="steady_time_force" y="F_c" cases="wob350" from="T_ss" to="T_ss + 10" title="Steady-state contact force"/>
  <plot name="steady_phase_plane" x="w_c" y="v_c" from="T_ss" title="Steady-state phase plane" vline="clearance, -clearance"/>
  <plot name="poincare" x="w_c" y="v_c" from="T_ss" sample_period="T_forcing" title="Poincaré section" vline="clearance, -clearance"/>
  <plot name="steady_phase_planes" x="w_c" y="v_c" cases="all" from="T_ss" title="Steady-state phase planes" vline="clearance, -clearance"/>
  <plot name="poincare_sections" x="w_c" y="v_c" cases="all" from="T_ss" sample_period="T_forcing" title="Poincaré sections" vline="clearance, -clearance"/>
</model>
