// The vibration-assisted drilling study model through the XML path (size, static start of the shock
// sub, energy audit of a short run) and the build note when components disagree about WOB.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "sim/integrator.h"
#include "sim/static_equilibrium.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

bool has_note(const xml::BuiltModel& b, const std::string& part) {
  return std::any_of(b.notes.begin(), b.notes.end(), [&](const std::string& n) { return n.find(part) != n.npos; });
}

std::string wob_model(const std::string& bit_wob, const std::string& bha_wob) {
  return R"(<model name="m">
  <parameter name="WOB" value="100e3"/>
  <component id="rod" type="AxialRod" length="30" outer_diameter="0.2" inner_diameter="0.07" segments="3"/>
  <component id="bit" type="BitRock" wob=")" +
         bit_wob + R"(" rock_stiffness="1e9"/>
  <connect from="rod.bottom" to="bit.bit"/>
  <component id="bha" type="Bha" modes="2" planes="1" wob=")" +
         bha_wob + R"(" include_weight="0">
    <section length="20" outer_diameter="0.2"/>
  </component>
  <simulation t_end="0.1" dt_out="0.01"/>
</model>)";
}

TEST(WobAgreement, NoteWhenBitAndBhaDisagree) {
  const auto differ = xml::load_string(wob_model("WOB", "150e3"));
  EXPECT_TRUE(has_note(differ, "disagree about the weight on bit"));
  EXPECT_TRUE(has_note(differ, "'bit' (wob = 100000 N)"));
  EXPECT_TRUE(has_note(differ, "'bha' (wob = 150000 N)"));
  EXPECT_FALSE(has_note(xml::load_string(wob_model("WOB", "WOB")), "disagree"));
}

// The sub starts at its static stroke (WOB - buoyed weight of the 31 m of 8 in x 2-13/16 in collar
// below it) / k, computed here from the sizes; >= 200 states; a short run closes the energy audit.
// (Whether the figures agree with the thesis is the study page's business, not a unit test's.)
TEST(VibrationAssistedStudy, ModelSizeStaticStrokeAndEnergyAudit) {
  const std::string path = std::string(DRILLBOND_SOURCE_DIR) + "/models/vibration_assisted_drilling.xml";
  auto built = xml::load_file(path);
  auto& m = *built.model;
  EXPECT_GE(m.physical_state_count(), 200u);
  EXPECT_FALSE(has_note(built, "disagree"));
  const double Do = 8 * 0.0254, Di = 2.8125 * 0.0254;
  const double W_below = (7850 - 1200) * 9.81 * std::numbers::pi * (Do * Do - Di * Di) / 4 * 31;
  const double stroke0 = (100e3 - W_below) / 5e6;
  const auto& names = built.probe_names;
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  std::vector<double> x(m.state_size()), y(m.probe_count());
  m.initial_state(x.data());
  m.sample_outputs(0.0, x.data(), y.data());
  EXPECT_NEAR(y[col("stroke")], stroke0, 1e-9 * stroke0);
  EXPECT_NEAR(y[col("F_sub")], 100e3 - W_below, 1e-6 * 100e3);
  // At rest on the static state the bit sees WOB plus the rock damping against the profile's
  // start: c_r (0 - s0 N_b Omega) with s0 = 1 mm, 3 lobes at 100 rpm.
  EXPECT_NEAR(y[col("F_bit")], 100e3 - 1e5 * 1e-3 * 3 * 2 * std::numbers::pi * 100 / 60, 1e-6 * 100e3);
  IntegratorSettings s;
  s.method = "dopri5";
  s.t_end = 0.3;
  s.dt_out = 0.01;
  s.accuracy = 1e-8;
  double worst = 0, scale = 0;
  const auto out = integrate(m, s, [&](double t, const double* xs) {
    const auto a = m.energy_audit(t, xs);
    scale = std::max({scale, std::fabs(a.stored), std::fabs(a.supplied), std::fabs(a.dissipated)});
    worst = std::max(worst, std::fabs(a.residual));
    return true;
  });
  ASSERT_EQ(out.reason, StopReason::Completed) << out.message;
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-5 * scale);
}

// With its excitations off (flat rock s0 = 0, tool pressure 0, no unbalance) the study's string, with
// the coupled BHA holding its static compression (end_prestress), must start at rest: the reference
// is no motion at all. Every state stays at its start and the static solve returns the start state.
TEST(VibrationAssistedStudy, WithoutExcitationTheCoupledStringStartsAtItsStaticState) {
  const std::string path = std::string(DRILLBOND_SOURCE_DIR) + "/models/vibration_assisted_drilling.xml";
  xml::BuildOptions o;
  o.overrides = {{"s0", 0.0}, {"dp_tool", 0.0}, {"e_unb", 0.0}};
  auto built = xml::load_file(path, o);
  auto& m = *built.model;
  const Eigen::VectorXd x0 = initial_state_vector(m);
  std::vector<double> f(m.state_size());
  m.derivatives(0.0, x0.data(), f.data());
  double worst_rate = 0;
  std::string worst_state;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!m.is_quadrature_state(i) && std::fabs(f[i]) > worst_rate) {
      worst_rate = std::fabs(f[i]);
      worst_state = m.state_name(i);
    }
  // Rates are forces [N] on momenta and velocities [m/s] on springs; WOB is 1e5 N.
  EXPECT_LT(worst_rate, 1e-6) << worst_state;
  const StaticSolution s = solve_static(m, x0);
  ASSERT_TRUE(s.converged) << s.message;
  for (Eigen::Index i = 0; i < x0.size(); ++i)
    EXPECT_NEAR(s.x[i], x0[i], 1e-9 * std::max(1.0, std::fabs(x0[i]))) << m.state_name(static_cast<std::size_t>(i));

  const auto& names = built.probe_names;
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  IntegratorSettings is;
  is.method = "dopri5";
  is.t_end = 0.2;
  is.dt_out = 0.01;
  is.accuracy = 1e-8;
  std::vector<double> y(m.probe_count());
  double moved = 0, n_bha = 0;
  const auto out = integrate(m, is, [&](double t, const double* xs) {
    m.sample_outputs(t, xs, y.data());
    moved = std::max({moved, std::fabs(y[col("u_bit")]), std::fabs(y[col("u_above_sub")]), std::fabs(y[col("r3")])});
    n_bha = y[col("N_bha")];
    return true;
  });
  ASSERT_EQ(out.reason, StopReason::Completed) << out.message;
  EXPECT_LT(moved, 1e-12);  // [m]
  // The BHA's mean compression: WOB less the buoyed weight between the bit and each segment's middle, averaged over six
  // equal segments of the 28 m (mean s_mid = 14 m).
  const double Do = 8 * 0.0254, Di = 2.8125 * 0.0254;
  const double wb = (7850 - 1200) * 9.80665 * std::numbers::pi * (Do * Do - Di * Di) / 4;
  EXPECT_NEAR(n_bha, 100e3 - wb * 14, 1e-6 * 100e3);
}

}  // namespace
}  // namespace drillbond
