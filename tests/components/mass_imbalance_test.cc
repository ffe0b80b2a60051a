// MassImbalance: F(t) = m_e e Omega^2 cos(Omega t + phase) driving a free mass, checked against the
// integrated closed form v(t) = F0/(M Omega) (sin(Omega t + phase) - sin(phase)); power and energy.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "compiler/compiled_model.h"
#include "components/component.h"
#include "components/mass_imbalance.h"
#include "lateral_assembly.h"

namespace drillbond {
namespace {

using namespace drillbond::lateral_testing;
constexpr double pi = std::numbers::pi;

TEST(MassImbalance, ForceOnFreeMassMatchesClosedForm) {
  // m_e = 2 kg at e = 5 cm, 120 rpm: Omega = 4 pi rad/s, F0 = m_e e Omega^2 = 15.791 N.
  const double me = 2.0, ecc = 0.05, rpm = 120.0, phase = 0.3, M = 50.0;
  const double W = rpm * 2 * pi / 60, F0 = me * ecc * W * W;
  Assembly a;
  auto& unb = a.add("MassImbalance", "unb", {{"mass", me}, {"eccentricity", ecc}, {"rpm", rpm}, {"phase", phase}});
  EXPECT_NEAR(dynamic_cast<dc::MassImbalance&>(unb).force_amplitude(), F0, 1e-13 * F0);
  EXPECT_NEAR(F0, 15.7914, 1e-4);
  a.graph.add_element(plain("M", ElementKind::I, std::make_shared<LinearLaw>(1 / M, true), {0.0}));
  a.graph.add_element(plain("v", ElementKind::One));
  a.graph.add_bond("v", "M");
  a.connect("unb.port", "v");
  a.probe("F", "unb", "force");
  a.probe("P", "unb", "power");
  auto m = a.compile();
  EXPECT_TRUE(m->is_linear());  // a time-varying source keeps the model affine
  double ferr = 0, verr = 0, perr = 0;
  const auto x = run_rk4(*m, 1.3, 13000, 10, [&](double t, const double* xs) {
    const auto o = outputs_at(*m, t, xs);
    const double F = F0 * std::cos(W * t + phase), v = F0 / (M * W) * (std::sin(W * t + phase) - std::sin(phase));
    ferr = std::max(ferr, std::fabs(o[0] - F));
    verr = std::max(verr, std::fabs(xs[0] / M - v));
    perr = std::max(perr, std::fabs(o[1] - F * v));
  });
  EXPECT_LT(ferr, 1e-13 * F0);
  EXPECT_LT(verr, 1e-11 * F0 / (M * W));
  EXPECT_LT(perr, 1e-11 * F0 * F0 / (M * W));
  // All supplied work is kinetic energy: E_supplied = M v^2 / 2.
  const auto audit = m->energy_audit(1.3, x.data());
  EXPECT_NEAR(audit.supplied, 0.5 * x[0] * x[0] / M, 1e-12 * F0 * F0 / (M * W * W));
  EXPECT_EQ(m->topology().element(*m->topology().find("unb")).law->describe({}), "15.7914 * cos(12.5664 * t + 0.3)");
}

TEST(MassImbalance, Errors) {
  const auto make = [](std::map<std::string, double> p) {
    std::map<std::string, dc::RawParameter> raw;
    for (const auto& [k, v] : p) raw[k] = dc::RawParameter{v, {}};
    return dc::create_component("MassImbalance", "unb", {"m.xml", 2}, raw, {});
  };
  // rpm may be left out only for an unbalance turning with a rotation (its spin port connected).
  auto no_rpm = make({{"mass", 1.0}, {"eccentricity", 0.1}});
  BondGraph g0;
  std::string e = error_of([&] { no_rpm->build(dc::Wiring().context(*no_rpm, g0)); });
  EXPECT_TRUE(contains(e, "needs 'rpm'")) << e;
  EXPECT_TRUE(contains(e, "unb.spin")) << e;
  e = error_of([&] { make({{"mass", -1.0}, {"eccentricity", 0.1}, {"rpm", 60.0}}); });
  EXPECT_TRUE(contains(e, "parameter 'mass' = -1 must be >= 0 kg")) << e;
  auto c = make({{"mass", 1.0}, {"eccentricity", 0.1}, {"rpm", 60.0}});
  BondGraph g;
  dc::Wiring wiring;
  e = error_of([&] { c->build(wiring.context(*c, g)); });
  EXPECT_TRUE(contains(e, "component 'unb': port 'port' is not connected")) << e;
  e = error_of([&] { wiring.attach(*c, "bha"); });
  EXPECT_TRUE(contains(e, "has no port 'bha' (ports: port, spin)")) << e;
  wiring.attach(*c, "port");
  e = error_of([&] { wiring.attach(*c, "port"); });
  EXPECT_TRUE(contains(e, "connected more than once")) << e;
  e = error_of([&] { c->output("torque"); });
  EXPECT_TRUE(contains(e, "has no output 'torque' (outputs: force, power)")) << e;
  e = error_of([&] {
    std::map<std::string, dc::RawParameter> raw{{"mass", {1.0, {}}}, {"eccentricity", {0.1, {}}}, {"rpm", {6.0, {}}}};
    dc::create_component("MassImbalance", "unb", {}, raw, {{"p", 1.0, {"m.xml", 5}}});
  });
  EXPECT_TRUE(contains(e, "takes no <point> children")) << e;
}

}  // namespace
}  // namespace drillbond
