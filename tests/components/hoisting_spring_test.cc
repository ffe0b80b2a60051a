#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "axial_assembly.h"
#include "compiler/compiled_model.h"
#include "components/axial_rod.h"
#include "components/bit_rock.h"
#include "components/component.h"
#include "components/hoisting_spring.h"
#include "components/shock_sub.h"

namespace drillbond {
namespace {

using namespace drillbond::axial_testing;
// Constant force F (an Se pushing the hook down) on a massless hoist: c u' + k u = F, so
// u(t) = F/k (1 - exp(-k t / c)), static deflection F/k, hook load variation -> F.
TEST(HoistingSpring, StaticDeflectionUnderConstantForceMassless) {
  const double k = 1e7, c = 1e6, F = 3e5;
  Assembly a;
  a.add("HoistingSpring", "hoist", {{"stiffness", k}, {"damping", c}});
  a.element("load", ElementKind::Se, cst(F));
  a.connect("load", "hoist.port");
  auto m = a.compile({{"u", "hoist.displacement"}, {"hook", "hoist.hook_load_variation"}, {"v", "hoist.velocity"}});
  auto x = initial(*m);
  rk4_steps(*m, x, 0.0, 1e-4, 500, [](double, const std::vector<double>&) {});
  auto y = outputs(*m, 0.05, x);
  EXPECT_NEAR(y[0], F / k * (1 - std::exp(-k * 0.05 / c)), 1e-12);
  EXPECT_NEAR(y[1], F, 1e-6);  // massless: the hook carries the whole force at every instant
  EXPECT_NEAR(y[2], F / c * std::exp(-k * 0.05 / c), 1e-9);
  rk4_steps(*m, x, 0.05, 1e-4, 14500, [](double, const std::vector<double>&) {});
  y = outputs(*m, 1.5, x);
  EXPECT_NEAR(y[0], F / k * (1 - std::exp(-k * 1.5 / c)), 1e-12);
  EXPECT_NEAR(y[0], F / k, 1e-6 * F / k);  // static deflection F/k (e^-15 left)
}

// With a block mass m the same force gives the same static deflection F/k after the damped
// oscillation (w_n = sqrt(k/m), zeta = c/(2 sqrt(k m)) = 0.5) has died out, and the linear model's
// eigenvalues are -zeta w_n +- i w_n sqrt(1 - zeta^2).
TEST(HoistingSpring, StaticDeflectionAndEigenvaluesWithMass) {
  const double k = 1e7, m = 1e4, F = 3e5;
  const double wn = std::sqrt(k / m), c = 2 * 0.5 * std::sqrt(k * m);
  Assembly a;
  a.add("HoistingSpring", "hoist", {{"stiffness", k}, {"damping", c}, {"mass", m}});
  a.element("load", ElementKind::Se, cst(F));
  // Bond hoist -> Se (reversed on purpose): power e*v flows into the Se, so its effort F pushes the
  // hook UP; the physics is the same as a bond Se -> hoist with -F.
  a.connect("hoist.port", "load");
  auto model = a.compile({{"u", "hoist.displacement"}, {"hook", "hoist.hook_load_variation"}});
  auto x = initial(*model);
  rk4_steps(*model, x, 0.0, 1e-3, 1000, [](double, const std::vector<double>&) {});  // zeta w_n t = 15.8
  const auto y = outputs(*model, 1.0, x);
  EXPECT_NEAR(y[0], -F / k, 1e-6 * F / k);
  EXPECT_NEAR(y[1], -F, 1e-6 * F);
  Eigen::EigenSolver<Eigen::MatrixXd> es(jacobian_of(*model), false);
  std::complex<double> l = es.eigenvalues()[0];
  if (l.imag() < 0) l = std::conj(l);
  EXPECT_NEAR(l.real(), -0.5 * wn, 1e-9 * wn);
  EXPECT_NEAR(l.imag(), wn * std::sqrt(0.75), 1e-9 * wn);
}

// The ground end lowered at V (feed_rate) over a block mass M at rest: the deflection e = u - V t obeys
// M e'' + c e' + k e = 0 with e(0) = 0, e'(0) = -V, so e = -V/w_d exp(-zeta w_n t) sin(w_d t) and the
// hook velocity v = V + e' tends to the feed rate; the hook load variation is k e + c e'.
TEST(HoistingSpring, FeedRateLowersTheGroundEnd) {
  const double k = 1e6, c = 2e4, M = 1e3, V = 0.01;
  const double wn = std::sqrt(k / M), zeta = c / (2 * std::sqrt(k * M)), wd = wn * std::sqrt(1 - zeta * zeta);
  Assembly a;
  a.add("HoistingSpring", "hoist", {{"stiffness", k}, {"damping", c}, {"feed_rate", V}});
  a.mass("block", M, 0.0);
  a.connect("block", "hoist.port");
  auto m = a.compile({{"e", "hoist.displacement"}, {"v", "hoist.velocity"}, {"hook", "hoist.hook_load_variation"}});
  auto x = initial(*m);
  double t = 0;
  for (int check = 0; check < 4; ++check) {
    rk4_steps(*m, x, t, 1e-5, 5000, [](double, const std::vector<double>&) {});
    t += 0.05;
    const double decay = std::exp(-zeta * wn * t);
    const double e = -V / wd * decay * std::sin(wd * t);
    const double de = -V * decay * (std::cos(wd * t) - zeta * wn / wd * std::sin(wd * t));
    const auto y = outputs(*m, t, x);
    EXPECT_NEAR(y[0], e, 1e-9 * V) << "t = " << t;
    EXPECT_NEAR(y[1], V + de, 1e-8 * V) << "t = " << t;
    EXPECT_NEAR(y[2], k * e + c * de, 1e-6 * k * V / wn) << "t = " << t;
  }
}

// Rod hung from the hoist, free at the bottom. Continuous rod u = U(x) e^{iwt}, beta = w / c,
// U = cos(beta (L - x)) (free bottom). Top: E A U'(0) = (k - m w^2) U(0) (spring and block mass)
// => beta L tan(beta L) = (k - m c^2 beta^2) L / (E A), first root in (0, pi/2).
double hung_rod_f1(double k, double m, double L, double EA, double c) {
  auto g = [&](double b) { return b * L * std::tan(b * L) - (k - m * c * c * b * b) * L / EA; };
  double lo = 1e-12, hi = kPi / (2 * L) * (1 - 1e-12);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * c / (2 * kPi);
}

TEST(HoistingSpring, HungRodFirstModeMatchesContinuousSolution) {
  const double L = 100, E = 207e9, rho = 7850, A = kPi * (0.2032 * 0.2032 - 0.0714 * 0.0714) / 4;
  const double EA = E * A, c = std::sqrt(E / rho), k = EA / L;
  const std::map<std::string, double> rod{
      {"length", L},    {"youngs_modulus", E}, {"density", rho}, {"outer_diameter", 0.2032}, {"inner_diameter", 0.0714},
      {"segments", 200}};
  // Massless hoist: spring-type port onto the rod's mass-type top.
  {
    Assembly a;
    a.add("HoistingSpring", "hoist", {{"stiffness", k}});
    a.add("AxialRod", "rod", rod);
    a.connect("hoist.port", "rod.top");
    auto model = a.compile();
    const double f = frequencies_hz(jacobian_of(*model))[0], fx = hung_rod_f1(k, 0, L, EA, c);
    std::printf("  massless hoist: f1 = %.6f Hz, continuous %.6f Hz\n", f, fx);
    EXPECT_NEAR(f / fx - 1, 0.0, 2e-5);
  }
  // Hoist with a 2000-kg block: mass-type port onto the rod's spring-type top.
  {
    auto r = rod;
    r["top_end"] = 1;
    Assembly a;
    a.add("HoistingSpring", "hoist", {{"stiffness", k}, {"mass", 2000.0}});
    a.add("AxialRod", "rod", r);
    a.connect("rod.top", "hoist.port");
    auto model = a.compile();
    const double f = frequencies_hz(jacobian_of(*model))[0], fx = hung_rod_f1(k, 2000, L, EA, c);
    std::printf("  2000-kg block:  f1 = %.6f Hz, continuous %.6f Hz\n", f, fx);
    EXPECT_NEAR(f / fx - 1, 0.0, 2e-5);
  }
}

TEST(HoistingSpring, ParameterAndPortValidation) {
  auto make = [](std::map<std::string, double> p) {
    return error_of([&] {
      Assembly a;
      a.add("HoistingSpring", "hoist", p);
      a.compile();
    });
  };
  EXPECT_NE(make({}).find("missing required parameter 'stiffness'"), std::string::npos);
  EXPECT_NE(make({{"stiffness", 0}}).find("'stiffness' = 0 must be > 0"), std::string::npos);
  EXPECT_NE(make({{"stiffness", 1e6}, {"damping", -1}}).find("'damping' = -1 must be >= 0"), std::string::npos);
  EXPECT_NE(make({{"stiffness", 1e6}, {"mass", -1}}).find("'mass' = -1 must be >= 0"), std::string::npos);
  EXPECT_NE(make({{"stiffness", 1e6}}).find("neither damping nor mass"), std::string::npos);
  EXPECT_EQ(make({{"stiffness", 1e6}, {"mass", 10}}), "");
  Assembly a;
  auto& h = a.add("HoistingSpring", "hoist", {{"stiffness", 1e6}});
  dc::Wiring wiring;
  EXPECT_NE(error_of([&] { wiring.attach(h, "top"); }).find("has no port 'top' (ports: port)"), std::string::npos);
  wiring.attach(h, "port");
  EXPECT_NE(error_of([&] { wiring.attach(h, "port"); }).find("connected more than once"), std::string::npos);
  EXPECT_NE(error_of([&] { h.output("tension"); }).find("has no output 'tension'"), std::string::npos);
  EXPECT_EQ(*h.initial_displacement("port", {}), 0.0);
}

}  // namespace
}  // namespace drillbond
