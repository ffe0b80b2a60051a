// Dynamic blade friction of a Bha contact stabilizer (friction = mu, RadialFrictionLaw) against the
// closed form of a point mass sliding on a circular wall.
//
// The assembly: a collar of length L pinned at the bit with a free top and one mode kept, the rigid
// rotation about the bit (w = theta s, omega = 0 with no axial load). Seen at s = L / 2 it is a point
// mass m = (mu L^3 / 3) / (L / 2)^2 = 4 mu L / 3 (its kinetic energy mu L^3 theta'^2 / 6) with no
// lateral spring, and a contact stabilizer there puts it on a wall of radius c (the gauge clearance). Started on the
// wall with tangential speed v0 (forward, x toward y), it slides along the wall: the wall holds it on the circle with N
// = m v^2 / c and the Coulomb friction mu N opposes the sliding velocity of the blade surface v_t = r_b Omega + v
// (Jansen, "Nonlinear rotor dynamics as applied to oilwell drillstring vibrations", J. Sound Vib. 147 (1991)):
//   m dv/dt = -mu N sign(v_t) = -(mu m / c) v^2 sign(v_t),
// a Riccati equation with v(t) = v0 / (1 + s mu v0 t / c), s = sign(v_t). At Omega = 0 and at
// Omega > 0 (r_b Omega > v) the friction brakes the whirl (s = +1); at Omega < 0 (r_b |Omega| > v) it
// drives it (s = -1, a backward whirl relative to the rotation) until the blades roll on the wall,
// v = r_b |Omega| (v_t = 0: no friction work, the steady backward whirl).
//
// The wall is a linear contact of stiffness K = 1e11 N/m: the mass rides on r = c + N / K instead of c,
// N / (K c) = 1.2e-5 at v0 = 0.2 m/s and 6.4e-4 while rolling at 1.47 m/s; the start is on that radius
// (no radial oscillation). The tolerances below (2e-4 on v for the sliding phases, 3e-3 on the rolling
// speed) are above these model errors and far below a sign or factor-2 error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "components/bha.h"
#include "sim/integrator.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

constexpr double kPi = std::numbers::pi;

struct SlidingCase {
  double L = 10, Do = 0.2032, Di = 0.0714, rho = 7850;  // the collar
  double hole = 0.3, blade = 0.28, mu = 0.3, K = 1e11, v0 = 0.2;
  double clearance() const { return 0.5 * (hole - blade); }
  double point_mass() const { return 4 * rho * kPi / 4 * (Do * Do - Di * Di) * L / 3; }  // 4 mu L / 3
  // On the wall at the radius where the contact force holds the circular motion at v0. The modal
  // coordinate is the top's deflection (shapes are scaled to max |w| = 1), twice the stabilizer's.
  double start_radius() const { return clearance() + point_mass() * v0 * v0 / (clearance() * K); }

  std::string model(double rpm) const {
    char text[4096];
    std::snprintf(text, sizeof text, R"(<model name="m">
  <component id="bha" type="Bha" planes="2" modes="1" element_length="0.5" include_weight="0"
             hole_diameter="%.17g" contact_stiffness="%.17g" rpm="%.17g" friction_velocity="1e-3"
             initial_amplitude="%.17g" initial_velocity_y="%.17g">
    <section length="%.17g" outer_diameter="%.17g" inner_diameter="%.17g" density="%.17g"/>
    <stabilizer name="stab" blade_diameter="%.17g" pinned="false" friction="%.17g"/>
    <section length="%.17g" outer_diameter="%.17g" inner_diameter="%.17g" density="%.17g"/>
    <top condition="free"/>
  </component>
  <probe name="x" component="bha" output="stab.x.displacement"/>
  <probe name="y" component="bha" output="stab.y.displacement"/>
  <probe name="vx" component="bha" output="stab.x.velocity"/>
  <probe name="vy" component="bha" output="stab.y.velocity"/>
  <probe name="N" component="bha" output="stab.side_force"/>
  <probe name="Ft" component="bha" output="stab.friction_force"/>
  <simulation t_end="1" dt_out="1e-3"/>
</model>)",
                  hole, K, rpm, 2 * start_radius(), 2 * v0, L / 2, Do, Di, rho, blade, mu, L / 2, Do, Di, rho);
    return text;
  }
};

struct History {
  std::vector<double> t;
  std::vector<std::vector<double>> probes;
};

History run(const std::string& text, double t_end, double dt) {
  auto built = xml::load_string(text);
  auto& m = *built.model;
  IntegratorSettings s;
  s.method = "dopri5";
  s.accuracy = 1e-10;
  s.t_end = t_end;
  s.dt_out = dt;
  History h;
  h.probes.resize(m.probe_count());
  std::vector<double> y(m.probe_count());
  const auto r = integrate(m, s, [&](double t, const double* x) {
    m.sample_outputs(t, x, y.data());
    h.t.push_back(t);
    for (std::size_t k = 0; k < y.size(); ++k) h.probes[k].push_back(y[k]);
    return true;
  });
  EXPECT_EQ(r.reason, StopReason::Completed) << r.message;
  return h;
}

// Tangential (whirl) speed along t = (-y, x) / r: positive forward, x toward y.
double whirl_speed(const History& h, std::size_t i) {
  const double x = h.probes[0][i], y = h.probes[1][i], vx = h.probes[2][i], vy = h.probes[3][i];
  return (x * vy - y * vx) / std::hypot(x, y);
}

// Largest relative error of the whirl speed against v0 / (1 + s mu v0 t / c) up to t_to.
double riccati_error(const SlidingCase& c, const History& h, double s, double t_to) {
  double worst = 0;
  for (std::size_t i = 0; i < h.t.size() && h.t[i] <= t_to; ++i) {
    const double v = c.v0 / (1 + s * c.mu * c.v0 * h.t[i] / c.clearance());
    worst = std::max(worst, std::fabs(whirl_speed(h, i) - v) / v);
  }
  return worst;
}

TEST(BhaBladeFriction, SlidingOnTheWallWithoutRotationDeceleratesAsTheRiccatiClosedForm) {
  const SlidingCase c;
  const History h = run(c.model(0.0), 1.0, 2e-4);
  // Over 1 s the speed falls to v0 / 7 (about one turn round the hole).
  const double err = riccati_error(c, h, +1, 1.0);
  std::printf("rpm 0: whirl speed %.5f m/s at 1 s (closed form %.5f), largest relative error %.2e\n",
              whirl_speed(h, h.t.size() - 1), c.v0 / (1 + c.mu * c.v0 / c.clearance()), err);
  EXPECT_LT(err, 3e-4);
  // The wall's force holds the circle, N = m v^2 / c, on average over 0.1 s windows (the start leaves a
  // radial oscillation of about 3e-10 m at 860 Hz on the 1e-7 m penetration), and the friction is
  // -mu N along the whirl at every instant.
  for (std::size_t window = 0; window < 10; ++window) {
    double N = 0, centripetal = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < h.t.size(); ++i) {
      if (h.t[i] < 0.1 * window || h.t[i] >= 0.1 * (window + 1)) continue;
      const double v = whirl_speed(h, i);
      N += h.probes[4][i];
      centripetal += c.point_mass() * v * v / c.clearance();
      ++n;
      EXPECT_NEAR(h.probes[5][i], -c.mu * h.probes[4][i], 1e-6 * h.probes[4][i]) << "t = " << h.t[i];
    }
    std::printf("  %.1f-%.1f s: mean N %.2f N, m v^2 / c %.2f N\n", 0.1 * window, 0.1 * (window + 1), N / n,
                centripetal / n);
    EXPECT_NEAR(N, centripetal, 5e-3 * centripetal) << "window " << window;
  }
}

TEST(BhaBladeFriction, TheRotationsSignDecidesWhetherFrictionBrakesOrDrivesTheWhirl) {
  const SlidingCase c;
  const double rpm = 100, rb_omega = 0.5 * c.blade * rpm * 2 * kPi / 60;  // 1.47 m/s > v0
  // Forward rotation (with the whirl): the blade surface slides forward, the friction brakes as at rest.
  const History forward = run(c.model(rpm), 0.5, 1e-3);
  const double err_forward = riccati_error(c, forward, +1, 0.5);
  // Backward rotation: the surface slides backward, the friction drives the whirl,
  // v = v0 / (1 - mu v0 t / c), until the blades roll at v = r_b |Omega| (at t = 0.144 s here).
  const History backward = run(c.model(-rpm), 0.5, 1e-3);
  const double err_backward = riccati_error(c, backward, -1, 0.1);
  const double rolling = whirl_speed(backward, backward.t.size() - 1);
  std::printf(
      "rpm +%g: relative error %.2e; rpm -%g: relative error %.2e up to 0.1 s, whirl speed at 0.5 s %.5f m/s "
      "(rolling r_b |Omega| = %.5f)\n",
      rpm, err_forward, rpm, err_backward, rolling, rb_omega);
  EXPECT_LT(err_forward, 3e-4);
  EXPECT_LT(err_backward, 3e-4);
  // Friction along +t (it pushes the whirl forward) while sliding backward, -t while sliding forward.
  EXPECT_GT(backward.probes[5][50], 0.0);
  EXPECT_LT(forward.probes[5][50], 0.0);
  EXPECT_NEAR(rolling, rb_omega, 1e-4 * rb_omega);
}

TEST(BhaBladeFriction, WithoutFrictionTheFrictionForceExistsAndReadsZeroWhileTheWhirlKeepsItsSpeed) {
  // A sweep over friction from 0 probes friction_force at every point: at 0 there is no friction field,
  // the output is still there and the mass slides round the wall at v0 (m dv/dt = 0).
  SlidingCase c;
  c.mu = 0;
  const History h = run(c.model(0.0), 0.2, 1e-3);
  double worst = 0;
  for (std::size_t i = 0; i < h.t.size(); ++i) {
    EXPECT_EQ(h.probes[5][i], 0.0) << "t = " << h.t[i];
    worst = std::max(worst, std::fabs(whirl_speed(h, i) - c.v0) / c.v0);
  }
  std::printf("friction 0: largest relative deviation of the whirl speed from v0 %.2e, side force %.3g N\n", worst,
              h.probes[4].back());
  EXPECT_LT(worst, 3e-4);
  EXPECT_GT(h.probes[4].back(), 0.0) << "on the wall: the side force holds the circle";
}

}  // namespace
}  // namespace drillbond
