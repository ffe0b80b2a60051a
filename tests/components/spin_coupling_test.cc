// Axial-torsional-lateral coupling through the `spin` ports (issue 18): the wall friction of a
// RadialContact loads the rotation it is connected to, and a rotating unbalance turns with (and
// loads) the rotation. References are closed forms (Coulomb deceleration of a rigid collar, the
// steady response of a damped oscillator to a rotating force) and energy balances computed here from
// the probes, independent of the energy audit, which must close as well.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <map>
#include <string>

#include "compiler/compiled_model.h"
#include "components/component.h"
#include "lateral_assembly.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

using namespace drillbond::lateral_testing;

// A plane held still: a 1-junction driven by a zero flow source.
void add_held_plane(Assembly& a, const std::string& id) {
  a.graph.add_element(plain(id, ElementKind::One));
  a.graph.add_element(plain(id + ".hold", ElementKind::Sf, std::make_shared<ConstantLaw>(0.0)));
  a.graph.add_bond(id + ".hold", id);
}

// A rotor: a 1-junction with a polar inertia J turning at omega0.
void add_rotor(Assembly& a, const std::string& id, double J, double omega0) {
  a.graph.add_element(plain(id, ElementKind::One));
  a.graph.add_element(plain(id + ".J", ElementKind::I, std::make_shared<LinearLaw>(1.0 / J, true), {J * omega0}));
  a.graph.add_bond(id, id + ".J");
}

// A lateral oscillator plane: mass M, spring k, damper c on one 1-junction.
void add_oscillator_plane(Assembly& a, const std::string& id, double M, double k, double c) {
  a.graph.add_element(plain(id, ElementKind::One));
  a.graph.add_element(plain(id + ".M", ElementKind::I, std::make_shared<LinearLaw>(1.0 / M, true), {0.0}));
  a.graph.add_element(plain(id + ".k", ElementKind::C, std::make_shared<LinearLaw>(k), {0.0}));
  a.graph.add_element(plain(id + ".c", ElementKind::R, std::make_shared<LinearLaw>(c)));
  a.graph.add_bond(id, id + ".M");
  a.graph.add_bond(id, id + ".k");
  a.graph.add_bond(id, id + ".c");
}

// Assembly::compile with the probes asked for after the components are built: which outputs a spin
// port adds is known only then (the XML loader asks for probes after building, too).
std::unique_ptr<CompiledModel> compile_probed(Assembly& a, const std::vector<std::array<std::string, 3>>& probes) {
  dc::Wiring wiring;
  const auto resolve = [&](const std::string& s) {
    const auto dot = s.find('.');
    dc::Component* comp = dot != std::string::npos ? a.find(s.substr(0, dot)) : nullptr;
    return comp ? wiring.attach(*comp, s.substr(dot + 1)) : dc::Wiring::plain(s);
  };
  std::vector<std::pair<dc::Wiring::End, dc::Wiring::End>> ends;
  for (const auto& c : a.conns) {
    ends.emplace_back(resolve(c.from), resolve(c.to));
    wiring.connect(ends.back().first, ends.back().second);
  }
  wiring.resolve(a.graph);
  for (auto& [id, c] : a.parts) wiring.build(*c, a.graph);
  for (const auto& [id, x0] : a.initial_states) a.graph.element(*a.graph.find(id)).initial_state = x0;
  for (auto& [from, to] : ends) a.graph.add_bond(from.element, to.element);
  for (const auto& [name, comp, out] : probes) a.probe(name, comp, out);
  return CompiledModel::compile(std::move(a.graph), a.probes, CompileOptions{});
}

std::map<std::string, double> wall_params(double c, double K, double mu, double rc, double vreg) {
  return {{"clearance", c}, {"stiffness", K},      {"exponent", 1.0},
          {"friction", mu}, {"collar_radius", rc}, {"friction_velocity", vreg}};
}

// A rigid collar of polar inertia J spinning at Omega0, pressed d beyond the clearance (normal force
// N = K d) with its lateral motion held: Coulomb friction mu N at radius r_c decelerates it uniformly,
// Omega(t) = Omega0 - mu N r_c t / J until it stops at t_s = J Omega0 / (mu N r_c), and all its kinetic
// energy J Omega0^2 / 2 goes into the friction.
TEST(SpinCoupling, WallFrictionStopsACollarAtTheCoulombRate) {
  const double c = 0.01, K = 1e7, d = 1e-3, mu = 0.3, rc = 0.1, vreg = 1e-3, J = 10.0, w0 = 10.0;
  const double N = K * d, decel = mu * N * rc / J, t_stop = w0 / decel;
  Assembly a;
  a.add("RadialContact", "wall", wall_params(c, K, mu, rc, vreg));
  add_held_plane(a, "px");
  add_held_plane(a, "py");
  add_rotor(a, "rot", J, w0);
  a.connect("px", "wall.x");
  a.connect("py", "wall.y");
  a.connect("rot", "wall.spin");
  a.initial_states["wall.wall"] = {c + d, 0.0};
  auto m = compile_probed(
      a, {{"w", "wall", "angular_velocity"}, {"T", "wall", "friction_torque"}, {"P", "wall", "friction_power"}});
  double worst_w = 0, worst_T = 0, work = 0, P_prev = 0, t_prev = 0, worst_audit = 0, min_P = 0;
  const double E0 = 0.5 * J * w0 * w0;
  const auto x_end = run_rk4(*m, 1.5 * t_stop, 150000, 10, [&](double t, const double* x) {
    const auto o = outputs_at(*m, t, x);
    if (t < 0.97 * t_stop) {  // r_c Omega > 30 v_reg: tanh = 1 to 1e-26
      worst_w = std::max(worst_w, std::fabs(o[0] - (w0 - decel * t)));
      worst_T = std::max(worst_T, std::fabs(o[1] - mu * N * rc));
    }
    work += 0.5 * (o[2] + P_prev) * (t - t_prev);  // trapezoid of the friction power
    P_prev = o[2];
    t_prev = t;
    min_P = std::min(min_P, o[2]);
    worst_audit = std::max(worst_audit, std::fabs(m->energy_audit(t, x).residual));
  });
  const auto o_end = outputs_at(*m, 1.5 * t_stop, x_end.data());
  EXPECT_LT(worst_w, 1e-9 * w0) << "Omega(t) against Omega0 - mu N r_c t / J";
  EXPECT_LT(worst_T, 1e-9 * mu * N * rc);
  EXPECT_LT(std::fabs(o_end[0]), 1e-9 * w0) << "the collar has stopped";
  EXPECT_GE(min_P, -1e-9 * mu * N * rc * w0) << "friction never generates power";
  EXPECT_NEAR(work, E0, 1e-4 * E0) << "friction work = kinetic energy lost";
  const auto audit = m->energy_audit(1.5 * t_stop, x_end.data());
  EXPECT_NEAR(audit.dissipated, E0, 1e-6 * E0);
  EXPECT_LT(worst_audit, 1e-8 * E0);
}

// Power split of the friction with the spin port connected: at a point pressed d into the wall at +x
// whirling at v along +y while the collar turns at Omega, the friction force mu N tanh(v_t / v_reg)
// (v_t = r_c Omega + v) acts on the point against +y and its torque, r_c times it, against Omega;
// its power, force * v + torque * Omega = mu N tanh(v_t / v_reg) v_t, is the dissipation.
TEST(SpinCoupling, FrictionSplitsBetweenWhirlAndRotation) {
  const double c = 0.01, K = 1e7, d = 4e-3, mu = 0.3, rc = 0.1016, mass = 50.0, J = 2.0;
  const double N = K * d;
  for (const auto& [w, v] : std::vector<std::pair<double, double>>{{8.0, 0.0}, {8.0, -0.5}, {8.0, -1.2}, {-3, 0.2}}) {
    const double vreg = 0.3;  // tanh away from saturation: a factor on r_c or Omega shows
    Assembly a;
    a.add("RadialContact", "wall", wall_params(c, K, mu, rc, vreg));
    for (const char* pl : {"px", "py"}) {
      a.graph.add_element(plain(pl, ElementKind::One));
      a.graph.add_element(
          plain(std::string(pl) + ".I", ElementKind::I, std::make_shared<LinearLaw>(1 / mass, true), {0.0}));
      a.graph.add_bond(pl, std::string(pl) + ".I");
    }
    add_rotor(a, "rot", J, 0.0);
    a.connect("px", "wall.x");
    a.connect("py", "wall.y");
    a.connect("rot", "wall.spin");
    auto m = compile_probed(a, {{"P", "wall", "friction_power"}});
    const ModelLayout layout(*m);
    std::vector<double> x(m->state_size(), 0.0), dx(m->state_size());
    x[layout.state_index("wall.wall", 0)] = c + d;
    x[layout.state_index("py.I")] = mass * v;
    x[layout.state_index("rot.J")] = J * w;
    m->derivatives(0.0, x.data(), dx.data());
    const double vt = rc * w + v, Ft = mu * N * std::tanh(vt / vreg);
    EXPECT_NEAR(dx[layout.state_index("px.I")], -N, 1e-9 * N);
    EXPECT_NEAR(dx[layout.state_index("py.I")], -Ft, 1e-9 * N) << "Omega " << w << " v " << v;
    EXPECT_NEAR(dx[layout.state_index("rot.J")], -Ft * rc, 1e-9 * N * rc) << "Omega " << w << " v " << v;
    EXPECT_NEAR(outputs_at(*m, 0.0, x.data())[0], Ft * vt, 1e-9 * N * std::fabs(vt)) << "Omega " << w;
  }
}

// A whirling point mass rubbing the wall while the collar turns freely: the friction couples the
// whirl and the rotation; nothing is supplied, the friction dissipates only, and the audit closes.
TEST(SpinCoupling, WhirlAgainstAFreeCollarDissipatesAndClosesTheAudit) {
  const double c = 0.01, mass = 50.0, J = 0.5;
  Assembly a;
  a.add("RadialContact", "wall", wall_params(c, 1e8, 0.3, 0.1, 1e-2));
  for (const char* pl : {"px", "py"}) add_oscillator_plane(a, pl, mass, 1e5, 0.0);
  add_rotor(a, "rot", J, 20.0);
  a.connect("px", "wall.x");
  a.connect("py", "wall.y");
  a.connect("rot", "wall.spin");
  a.initial_states["px.M"] = {mass * 1.0};  // 1 m/s towards +x, into the wall
  a.initial_states["py.M"] = {mass * 0.5};
  auto m = compile_probed(a, {{"P", "wall", "friction_power"}, {"F", "wall", "force"}});
  std::vector<double> x0(m->state_size());
  m->initial_state(x0.data());
  const double E0 = m->stored_energy(0, x0.data());
  EXPECT_NEAR(E0, 0.5 * mass * 1.25 + 0.5 * J * 400, 1e-9 * E0);
  double min_P = 0, max_F = 0, worst = 0;
  run_rk4(*m, 0.5, 500000, 50, [&](double t, const double* x) {
    const auto o = outputs_at(*m, t, x);
    min_P = std::min(min_P, o[0]);
    max_F = std::max(max_F, o[1]);
    worst = std::max(worst, std::fabs(m->energy_audit(t, x).residual));
  });
  EXPECT_GT(max_F, 0.0) << "the point reaches the wall";
  EXPECT_GE(min_P, -1e-9) << "with the rotation connected the friction only dissipates";
  EXPECT_LT(worst, 1e-6 * E0);
}

// Rotating unbalance m e on a two-plane oscillator (M, k, c) driven through the spin port by a speed
// source at Omega: the steady orbit is a circle of radius m e Omega^2 / |k - M Omega^2 + i c Omega|
// (Den Hartog, Mechanical Vibrations, sec. 3.3), and the drive supplies the damper's c (Omega X)^2,
// i.e. the reaction torque c Omega X^2.
TEST(SpinCoupling, UnbalanceDrivenAtConstantSpeedReachesTheClosedFormOrbit) {
  const double M = 100, k = 1e5, c = 200, me = 0.1, W = 25.0;
  const double X = me * W * W / std::abs(std::complex<double>(k - M * W * W, c * W));
  Assembly a;
  a.add("RotatingUnbalance", "unb", {{"mass", 2.0}, {"eccentricity", me / 2.0}});
  add_oscillator_plane(a, "px", M, k, c);
  add_oscillator_plane(a, "py", M, k, c);
  a.graph.add_element(plain("drive", ElementKind::Sf, std::make_shared<ConstantLaw>(W)));
  a.connect("unb.x", "px");
  a.connect("unb.y", "py");
  a.connect("drive", "unb.spin");
  auto m = compile_probed(a, {{"torque", "unb", "torque"}, {"angle", "unb", "angle"}});
  const ModelLayout layout(*m);
  const std::size_t ix = layout.state_index("px.k"), iy = layout.state_index("py.k");
  double r_min = 1e300, r_max = 0, T_min = 1e300, T_max = -1e300, angle_err = 0, worst = 0;
  run_rk4(*m, 16.0, 160000, 10, [&](double t, const double* x) {
    const auto o = outputs_at(*m, t, x);
    angle_err = std::max(angle_err, std::fabs(o[1] - W * t));
    worst = std::max(worst, std::fabs(m->energy_audit(t, x).residual));
    if (t < 14.0) return;
    const double r = std::hypot(x[ix], x[iy]);
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
    T_min = std::min(T_min, o[0]);
    T_max = std::max(T_max, o[0]);
  });
  EXPECT_NEAR(r_min, X, 1e-5 * X);
  EXPECT_NEAR(r_max, X, 1e-5 * X);
  EXPECT_NEAR(T_min, c * W * X * X, 1e-4 * c * W * X * X);
  EXPECT_NEAR(T_max, c * W * X * X, 1e-4 * c * W * X * X);
  EXPECT_LT(angle_err, 1e-9 * W * 16.0);
  EXPECT_LT(worst, 1e-8 * 0.5 * M * W * W * X * X);
}

// MassImbalance (one plane) driven the same way: the plane's steady amplitude is the same closed form.
TEST(SpinCoupling, SinglePlaneUnbalanceDrivenAtConstantSpeed) {
  const double M = 100, k = 1e5, c = 200, me = 0.1, W = 40.0;
  const double X = me * W * W / std::abs(std::complex<double>(k - M * W * W, c * W));
  Assembly a;
  a.add("MassImbalance", "unb", {{"mass", 1.0}, {"eccentricity", me}});
  add_oscillator_plane(a, "px", M, k, c);
  a.graph.add_element(plain("drive", ElementKind::Sf, std::make_shared<ConstantLaw>(W)));
  a.connect("unb.port", "px");
  a.connect("drive", "unb.spin");
  auto m = a.compile();
  const std::size_t ix = ModelLayout(*m).state_index("px.k");
  double x_min = 1e300, x_max = -1e300;
  run_rk4(*m, 16.0, 160000, 5, [&](double t, const double* x) {
    if (t < 14.0) return;
    x_min = std::min(x_min, x[ix]);
    x_max = std::max(x_max, x[ix]);
  });
  EXPECT_NEAR(x_max, X, 1e-4 * X);
  EXPECT_NEAR(x_min, -X, 1e-4 * X);
}

// With the rotor free (inertia J, no drive) the unbalance's work on the oscillator comes out of the
// rotation: J (Omega0^2 - Omega^2) / 2 = the oscillator's energy + the damper's work, both computed
// here from the states (not from the audit), and the audit closes too.
TEST(SpinCoupling, FreeRotorPaysForTheUnbalanceWork) {
  const double M = 100, k = 1e5, c = 200, J = 0.05, w0 = 25.0;
  Assembly a;
  a.add("RotatingUnbalance", "unb", {{"mass", 2.0}, {"eccentricity", 0.05}});
  add_oscillator_plane(a, "px", M, k, c);
  add_oscillator_plane(a, "py", M, k, c);
  add_rotor(a, "rot", J, w0);
  a.connect("unb.x", "px");
  a.connect("unb.y", "py");
  a.connect("rot", "unb.spin");
  auto m = a.compile();
  const ModelLayout layout(*m);
  const std::size_t iqx = layout.state_index("px.k"), iqy = layout.state_index("py.k");
  const std::size_t ipx = layout.state_index("px.M"), ipy = layout.state_index("py.M"),
                    ir = layout.state_index("rot.J");
  const double E0 = 0.5 * J * w0 * w0;
  double damper_work = 0, Pd_prev = 0, t_prev = 0, worst_balance = 0, worst_audit = 0, w_end = w0;
  run_rk4(*m, 6.0, 300000, 1, [&](double t, const double* x) {
    const double vx = x[ipx] / M, vy = x[ipy] / M, w = x[ir] / J;
    const double Pd = c * (vx * vx + vy * vy);
    damper_work += 0.5 * (Pd + Pd_prev) * (t - t_prev);
    Pd_prev = Pd;
    t_prev = t;
    const double lateral = 0.5 * M * (vx * vx + vy * vy) + 0.5 * k * (x[iqx] * x[iqx] + x[iqy] * x[iqy]);
    worst_balance = std::max(worst_balance, std::fabs(0.5 * J * (w0 * w0 - w * w) - lateral - damper_work));
    worst_audit = std::max(worst_audit, std::fabs(m->energy_audit(t, x).residual));
    w_end = w;
  });
  EXPECT_LT(w_end, 0.99 * w0) << "the rotor slows down";
  EXPECT_LT(worst_balance, 1e-6 * E0);
  EXPECT_LT(worst_audit, 1e-9 * E0);
}

// A Bha's contact stabilizer with friction, its spin port on a rotor: pressed d into the wall (the
// wall field's states set directly, the BHA at rest) the blade's friction mu K d tanh(r_b Omega / v_reg)
// (r_b = blade_diameter / 2) brakes the rotor by r_b times it, and the outputs say so. Then a run from a
// modal deflection 2 mm beyond the clearance: the rotor slows down and the audit closes.
TEST(SpinCoupling, BhaBladeFrictionLoadsTheRotationAtItsSpinPort) {
  const double K = 1e7, c = 0.01, rb = 0.14, mu = 0.3, vreg = 0.5, J = 5.0, d = 2e-3;
  const auto model = [&](double amplitude) {
    return xml::load_string(R"(<model name="m">
  <component id="bha" type="Bha" planes="2" modes="4" element_length="0.5" include_weight="0" hole_diameter="0.3"
             damping_ratio="0.02" contact_stiffness="1e7" contact_exponent="1" friction_velocity="0.5"
             initial_amplitude=")" +
                            std::to_string(amplitude) + R"(">
    <section length="10" outer_diameter="0.2032" inner_diameter="0.0714"/>
    <stabilizer name="stab" blade_diameter="0.28" pinned="false" friction="0.3"/>
    <section length="10" outer_diameter="0.2032" inner_diameter="0.0714"/>
  </component>
  <element id="rot" type="1"/> <element id="rotJ" type="I" inertance="5" p0="50"/> <bond from="rot" to="rotJ"/>
  <connect from="rot" to="bha.spin"/>
  <probe name="T" component="bha" output="stab.friction_torque"/>
  <probe name="Ft" component="bha" output="stab.friction_force"/>
  <simulation t_end="0.3"/>
</model>)");
  };
  auto built = model(0.0);
  auto& m = *built.model;
  const ModelLayout layout(m);
  std::vector<double> x(m.state_size(), 0.0), dx(m.state_size());
  for (const double w : {10.0, 2.0, -1.0}) {
    x[layout.state_index("bha.stab.wall", 0)] = c + d;
    x[layout.state_index("rotJ")] = J * w;
    m.derivatives(0.0, x.data(), dx.data());
    const double Ft = mu * K * d * std::tanh(rb * w / vreg);
    EXPECT_NEAR(dx[layout.state_index("rotJ")], -Ft * rb, 1e-9 * K * d) << "Omega " << w;
    const auto o = outputs_at(m, 0.0, x.data());
    EXPECT_NEAR(o[0], Ft * rb, 1e-9 * K * d) << "Omega " << w;
    EXPECT_NEAR(o[1], -Ft, 1e-9 * K * d) << "Omega " << w;
  }
  // Mode 1 of the pinned-pinned 20 m collar is 1 at the stabilizer: 12 mm puts it 2 mm into the wall.
  auto run = model(0.012);
  std::vector<double> x0(run.model->state_size());
  run.model->initial_state(x0.data());
  const double E0 = run.model->stored_energy(0, x0.data());
  double worst = 0;
  const auto x_end = run_rk4(*run.model, 0.3, 30000, 10, [&](double t, const double* xs) {
    worst = std::max(worst, std::fabs(run.model->energy_audit(t, xs).residual));
  });
  EXPECT_LT(x_end[ModelLayout(*run.model).state_index("rotJ")], 0.99 * J * 10.0) << "the rotor slows down";
  EXPECT_GT(run.model->energy_audit(0.3, x_end.data()).dissipated, 0.0);
  EXPECT_LT(worst, 1e-6 * E0);
}

// XML: a TopDrive + TorsionalRod string turning a RadialContact collar, and the error for a spin
// port connected to a lateral one.
TEST(SpinCoupling, XmlConnectsATorsionalRodToTheContactAndRefusesALateralPort) {
  const std::string head = R"(<model name="t">
  <component id="pipe" type="TorsionalRod" length="100" outer_diameter="0.127" inner_diameter="0.1086" segments="4"
             initial_rpm="60"/>
  <component id="wall" type="RadialContact" clearance="0.01" stiffness="1e7" exponent="1" friction="0.3"
             collar_radius="0.1"/>
  <element id="px" type="1"/> <element id="pxM" type="I" inertance="50"/> <bond from="px" to="pxM"/>
  <element id="py" type="1"/> <element id="pyM" type="I" inertance="50"/> <bond from="py" to="pyM"/>
  <connect from="px" to="wall.x"/>
  <connect from="py" to="wall.y"/>
)";
  const auto built = xml::load_string(head + R"(  <connect from="pipe.bottom" to="wall.spin"/>
  <simulation t_end="0.1"/>
</model>)");
  EXPECT_GT(built.model->state_size(), 0u);
  try {
    xml::load_string(head + R"(  <component id="unb" type="RotatingUnbalance" mass="1" eccentricity="0.1" rpm="60"/>
  <connect from="unb.x" to="wall.spin"/>
  <simulation t_end="0.1"/>
</model>)");
    FAIL() << "a lateral port on the spin port must be refused";
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(contains(msg, "<string>:11:")) << msg;
    EXPECT_TRUE(contains(msg, "wall.spin")) << msg;
    EXPECT_TRUE(contains(msg, "rotational")) << msg;
    EXPECT_TRUE(contains(msg, "lateral")) << msg;
  }
}

}  // namespace
}  // namespace drillbond
