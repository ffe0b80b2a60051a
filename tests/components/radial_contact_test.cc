// RadialContact: the two-plane wall law at known points, the friction sign, and the energy balance of a
// lossless two-plane BHA whirling against the wall (energy audit of the compiled model, local RK4).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "compiler/compiled_model.h"
#include "components/component.h"
#include "components/multi_span_bha.h"
#include "components/radial_contact.h"
#include "lateral_assembly.h"

namespace drillbond {
namespace {

using namespace drillbond::lateral_testing;

TEST(RadialContact, ForceAlongRadiusAndEnergy) {
  // c = 10 mm, K = 1e7 N/m^1.5; at (30, 40) mm: r = 50 mm, delta = 40 mm, F = 1e7 * 0.04^1.5 = 8e4 N.
  const dc::RadialContactLaw law(0.01, 1e7, 1.5);
  const double q[2] = {0.03, 0.04};
  double e[2];
  law.evaluate(q, e, {});
  EXPECT_NEAR(e[0], 8e4 * 0.6, 1e-6);
  EXPECT_NEAR(e[1], 8e4 * 0.8, 1e-6);
  EXPECT_NEAR(law.stored_energy(q, {}), 1e7 / 2.5 * std::pow(0.04, 2.5), 1e-9);
  // The Law default (numerical line integral) agrees with the closed form: the field is conservative.
  EXPECT_NEAR(law.Law::stored_energy(q, {}), law.stored_energy(q, {}), 1e-6 * law.stored_energy(q, {}));
  const double inside[2] = {0.006, -0.007};
  law.evaluate(inside, e, {});
  EXPECT_EQ(e[0], 0.0);
  EXPECT_EQ(e[1], 0.0);
  double g;
  law.event_functions(q, &g, {});
  EXPECT_NEAR(g, 0.04, 1e-15);
}

TEST(RadialContact, FrictionOpposesSurfaceSliding) {
  // Contact at +x, collar turning counter-clockwise (x -> y): its surface moves +y against the wall,
  // so the wall's friction on the string points -y (e, the string's force on the wall, is +y):
  // this is what drives backward whirl. A whirl velocity faster than -r_c Omega reverses it.
  const double rc = 0.1016, omega = 120 * 2 * std::numbers::pi / 60;
  const dc::RadialFrictionLaw f("w", 0.01, 1e7, 1.0, 0.3, rc, omega, 1e-4);
  double e[2];
  f.force(0.02, 0.0, 0.0, 0.0, e);  // F_n = 1e5 N
  EXPECT_NEAR(e[0], 0.0, 1e-9);
  EXPECT_NEAR(e[1], 0.3 * 1e5, 1e-6);
  f.force(0.02, 0.0, 0.0, -2 * rc * omega, e);  // sliding reversed
  EXPECT_NEAR(e[1], -0.3 * 1e5, 1e-6);
  f.force(0.0, -0.02, 0.0, 0.0, e);  // contact at -y: tangent (1, 0)
  EXPECT_NEAR(e[0], 0.3 * 1e5, 1e-6);
  f.force(0.005, 0.0, 0.0, 0.0, e);  // no contact, no friction
  EXPECT_EQ(e[0], 0.0);
  EXPECT_EQ(e[1], 0.0);
}

// The component reads collar_radius and rpm into the friction law: a point mass in each plane
// pressed d into the wall at +x, moving at v along +y. The wall pushes back K d along -x, and its
// friction on the string is -mu K d tanh((r_c Omega + v) / v_reg) along +y (Omega = 2 pi rpm / 60,
// the collar surface slides +y against the wall for counter-clockwise rotation). v_reg = r_c Omega
// keeps tanh away from saturation, so a factor on r_c or Omega shows.
TEST(RadialContact, CollarRadiusAndRpmSetTheSlidingSpeed) {
  const double c = 0.01, K = 1e7, mu = 0.3, rc = 0.1016, rpm = 100, d = 0.004, mass = 50.0;
  const double omega = 2 * std::numbers::pi * rpm / 60, vreg = rc * omega;
  for (double v : {0.0, -0.5 * rc * omega, 0.8 * rc * omega}) {
    Assembly a;
    a.add("RadialContact", "wall",
          {{"clearance", c},
           {"stiffness", K},
           {"exponent", 1.0},
           {"friction", mu},
           {"collar_radius", rc},
           {"rpm", rpm},
           {"friction_velocity", vreg}});
    for (const char* pl : {"px", "py"}) {
      a.graph.add_element(plain(pl, ElementKind::One));
      a.graph.add_element(
          plain(std::string(pl) + ".I", ElementKind::I, std::make_shared<LinearLaw>(1 / mass, true), {0.0}));
      a.graph.add_bond(pl, std::string(pl) + ".I");
    }
    a.connect("px", "wall.x");
    a.connect("py", "wall.y");
    auto m = a.compile();
    const ModelLayout layout(*m);
    std::vector<double> x(m->state_size(), 0.0), dx(m->state_size());
    x[layout.state_index("wall.wall", 0)] = c + d;
    x[layout.state_index("py.I")] = mass * v;
    m->derivatives(0.0, x.data(), dx.data());
    const double F = K * d;
    EXPECT_NEAR(dx[layout.state_index("px.I")], -F, 1e-9 * F) << "v " << v;
    EXPECT_NEAR(dx[layout.state_index("py.I")], -mu * F * std::tanh((rc * omega + v) / vreg), 1e-9 * F) << "v " << v;
  }
}

std::map<std::string, double> bha_params() {
  return {{"section1_length", 20.0},
          {"section1_outer_diameter", 0.2032},
          {"section1_inner_diameter", 0.0714},
          {"include_weight", 0.0},
          {"modes", 3.0},
          {"elements_per_span", 20.0},
          {"initial_amplitude", 0.02},
          {"initial_velocity_y", 0.05}};
}

TEST(RadialContact, LosslessWhirlConservesEnergy) {
  Assembly a;
  a.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  a.add("RadialContact", "wall", {{"clearance", 0.01}, {"stiffness", 1e8}, {"exponent", 1.5}});
  a.connect("bha.mid.x", "wall.x");
  a.connect("bha.mid.y", "wall.y");
  a.probe("r", "wall", "radial_deflection");
  a.probe("F", "wall", "force");
  a.probe("in", "wall", "in_contact");
  a.probe("theta", "wall", "orbit_angle");
  a.probe("rb", "bha", "mid.radial");
  auto m = a.compile();
  EXPECT_FALSE(m->is_linear());
  EXPECT_EQ(m->event_count(), 1u);
  std::vector<double> x0(m->state_size());
  m->initial_state(x0.data());
  const double E0 = m->stored_energy(0, x0.data());
  double worst = 0, maxF = 0, contacts = 0, r_err = 0;
  run_rk4(*m, 2.0, 200000, 100, [&](double t, const double* x) {
    const auto au = m->energy_audit(t, x);
    worst = std::max(worst, std::fabs(au.residual));
    const auto o = outputs_at(*m, t, x);
    maxF = std::max(maxF, o[1]);
    contacts += o[2];
    r_err = std::max(r_err, std::fabs(o[0] - o[4]));
  });
  std::printf("E0 = %.6g J, worst residual %.3g J, max contact force %.4g N, samples in contact %g\n", E0, worst, maxF,
              contacts);
  EXPECT_GT(maxF, 0.0);
  EXPECT_GT(contacts, 0.0);
  EXPECT_LT(worst, 1e-6 * E0);
  EXPECT_LT(r_err, 1e-15);  // the wall's states are the point's displacement
}

TEST(RadialContact, FrictionDissipatesWithoutRotation) {
  Assembly a;
  a.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  a.add("RadialContact", "wall",
        {{"clearance", 0.01}, {"stiffness", 1e8}, {"friction", 0.3}, {"friction_velocity", 1e-3}});
  a.connect("bha.mid.x", "wall.x");
  a.connect("bha.mid.y", "wall.y");
  a.probe("P", "wall", "friction_power");
  auto m = a.compile();
  double minP = 0, worst = 0, Ed = 0;
  std::vector<double> x0(m->state_size());
  m->initial_state(x0.data());
  const double E0 = m->stored_energy(0, x0.data());
  run_rk4(*m, 1.0, 200000, 100, [&](double t, const double* x) {
    minP = std::min(minP, outputs_at(*m, t, x)[0]);
    const auto au = m->energy_audit(t, x);
    worst = std::max(worst, std::fabs(au.residual));
    Ed = au.dissipated;
  });
  EXPECT_GE(minP, 0.0);  // Omega = 0: friction only takes power
  EXPECT_GT(Ed, 0.0);
  EXPECT_LT(worst, 1e-6 * E0);
  std::printf("friction dissipated %.4g J of %.4g J, residual %.3g J\n", Ed, E0, worst);
}

TEST(RadialContact, WithoutFrictionTheFrictionPowerExistsAndReadsZero) {
  // A probe on friction_power survives friction = 0 (a sweep's first point): no friction field, power 0,
  // and the whirl against the wall dissipates nothing.
  Assembly a;
  a.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  a.add("RadialContact", "wall", {{"clearance", 0.01}, {"stiffness", 1e8}, {"friction", 0.0}});
  a.connect("bha.mid.x", "wall.x");
  a.connect("bha.mid.y", "wall.y");
  a.probe("P", "wall", "friction_power");
  a.probe("F", "wall", "force");
  auto m = a.compile();
  double maxP = 0, maxF = 0, Ed = 0;
  run_rk4(*m, 1.0, 100000, 100, [&](double t, const double* x) {
    const auto o = outputs_at(*m, t, x);
    maxP = std::max(maxP, std::fabs(o[0]));
    maxF = std::max(maxF, o[1]);
    Ed = m->energy_audit(t, x).dissipated;
  });
  EXPECT_EQ(maxP, 0.0);
  EXPECT_GT(maxF, 0.0) << "the span reaches the wall";
  EXPECT_LT(std::fabs(Ed), 1e-9);
}

TEST(RadialContact, StartsFromPeerDisplacementAndNeedsBothPorts) {
  Assembly a;
  a.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  a.add("RadialContact", "wall", {{"clearance", 0.01}, {"stiffness", 1e8}});
  a.connect("bha.mid.x", "wall.x");
  a.connect("bha.mid.y", "wall.y");
  auto m = a.compile();
  std::vector<double> x0(m->state_size());
  m->initial_state(x0.data());
  const auto i = ModelLayout(*m).state_index("wall.wall", 0);
  EXPECT_NEAR(x0[i], 0.02 * a.get<dc::MultiSpanBha>("bha").shape(1, 10.0), 1e-15);
  EXPECT_FALSE(a.get<dc::RadialContact>("wall").notes().empty());  // starts in contact (20 mm > 10 mm)
  Assembly b;
  b.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  b.add("RadialContact", "wall", {{"clearance", 0.01}, {"stiffness", 1e8}});
  b.connect("bha.mid.x", "wall.x");
  EXPECT_TRUE(contains(error_of([&] { b.compile(); }), "port 'y' is not connected"));
}

}  // namespace
}  // namespace drillbond
