// models/stick_slip.xml (docs/studies/stick-slip.md): the bit sticks and breaks out at the static bit
// torque WOB R_b mu_s (a closed form of the friction law's parameters, not of the solver), the
// stick-slip cycle appears at 60 rpm and vanishes at 90 rpm and with the soft-torque top drive.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "sim/integrator.h"
#include "sim/linear_analysis.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

struct StickSlipRun {
  double severity = 0, mean = 0, max_stuck_torque = 0;
  std::size_t sliding_intervals = 0;
};

StickSlipRun run_stick_slip(const std::map<std::string, double>& overrides) {
  xml::BuildOptions opt;
  opt.overrides = overrides;
  auto built = xml::load_file(std::string(DRILLBOND_SOURCE_DIR) + "/models/stick_slip.xml", opt);
  auto& m = *built.model;
  const auto column = [&](const std::string& name) {
    const auto it = std::find(built.probe_names.begin(), built.probe_names.end(), name);
    EXPECT_NE(it, built.probe_names.end()) << name;
    return static_cast<std::size_t>(it - built.probe_names.begin());
  };
  const std::size_t bit = column("bit_speed"), tob = column("torque_on_bit");
  IntegratorSettings s;
  s.t_end = built.simulation.t_end;
  s.dt_out = built.simulation.dt_out;
  std::vector<double> y(m.probe_count()), w;
  StickSlipRun r;
  const RunOutcome out = integrate(m, s, [&](double t, const double* x) {
    m.sample_outputs(t, x, y.data());
    if (t >= 30.0) w.push_back(y[bit]);
    // Stuck (|w| below 1e-3 rad/s after the first break-out at about 7 s): the bit torque is the
    // pipe's, which may not exceed the static friction torque.
    if (t > 10.0 && std::fabs(y[bit]) < 1e-3) r.max_stuck_torque = std::max(r.max_stuck_torque, std::fabs(y[tob]));
    return true;
  });
  EXPECT_EQ(out.reason, StopReason::Completed) << out.message;
  r.sliding_intervals = out.stats.sliding.size();
  double sum = 0;
  for (double v : w) sum += v;
  r.mean = sum / static_cast<double>(w.size());
  const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
  r.severity = (*hi - *lo) / (2 * r.mean);
  return r;
}

TEST(StickSlipStudy, SticksAt60RpmAndBreaksOutAtTheStaticTorque) {
  const auto r = run_stick_slip({});
  EXPECT_GT(r.severity, 1.0);                        // the bit stops once per cycle and spins past twice the mean
  EXPECT_GT(r.sliding_intervals, 5u);                // one stick phase per 5.3 s cycle after the first break-out
  const double static_torque = 100e3 * 0.108 * 0.8;  // WOB R_b mu_s of the model's parameters
  EXPECT_GT(r.max_stuck_torque, 0.95 * static_torque);
  EXPECT_LT(r.max_stuck_torque, 1.001 * static_torque);
  EXPECT_NEAR(r.mean, 2 * std::numbers::pi, 0.1 * 2 * std::numbers::pi);  // the PI loop keeps the mean at the setpoint
}

TEST(StickSlipStudy, HigherRpmAndSoftTorqueCureIt) {
  const auto fast = run_stick_slip({{"rpm", 90}});
  EXPECT_LT(fast.severity, 0.01);
  EXPECT_NEAR(fast.mean, 3 * std::numbers::pi, 1e-3 * 3 * std::numbers::pi);
  const auto soft = run_stick_slip({{"soft", 1}});
  EXPECT_LT(soft.severity, 0.02);
  EXPECT_NEAR(soft.mean, 2 * std::numbers::pi, 1e-3 * 2 * std::numbers::pi);
}

std::string stick_slip_text() {
  std::ifstream in(std::string(DRILLBOND_SOURCE_DIR) + "/models/stick_slip.xml");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<Mode> modes_at_rest(const std::string& text, const std::map<std::string, double>& overrides) {
  xml::BuildOptions opt;
  opt.overrides = overrides;
  auto built = xml::load_string(text, opt);
  Eigen::VectorXd x(built.model->state_size());
  built.model->initial_state(x.data());
  return modes_from_matrix(linearize(*built.model, 0.0, x).A);
}

TEST(StickSlipStudy, ModesAtRestListTheTorsionalFrequencies) {
  // At rest the bit torque's sign(w) sits on its jump. The linearisation holds it on one side, so the
  // jump adds no damper (a central difference across it gave 7e13 N m s/rad, whose 1e11 Hz row set the
  // zero threshold and hid the pipe's modes). With the top drive's inertia made huge (the top held)
  // and no damping, the string is a pipe clamped at the top over the BHA inertia: its frequencies are
  // the roots of x tan x = J_pipe / J_bha, x = beta L, f = x c / (2 pi L), c = sqrt(G / rho)
  // (Dareing & Livesay 1968; Blevins, table 8-19).
  std::string text = stick_slip_text();
  const std::string drive = "inertia=\"500\"";
  ASSERT_NE(text.find(drive), std::string::npos);
  text.replace(text.find(drive), drive.size(), "inertia=\"1e12\"");
  const auto modes = modes_at_rest(text, {{"c_pipe", 0.0}, {"c_b", 0.0}});
  std::vector<double> f;
  // The held drive on its PI loop is a mode of 6e-6 Hz; the string's start above 0.1 Hz.
  for (const auto& m : modes)
    if (m.kind == ModeKind::Oscillatory && m.frequency_hz > 0.01) f.push_back(m.frequency_hz);
  ASSERT_GE(f.size(), 3u);
  const double L = 2500, G = 79.3e9, rho = 7850, od = 0.127, id = 0.1086;
  const double j_pipe = rho * std::numbers::pi / 32 * (std::pow(od, 4) - std::pow(id, 4)) * L;
  const double ratio = j_pipe / 130.0, c = std::sqrt(G / rho);
  for (int n = 0; n < 2; ++n) {
    double lo = n * std::numbers::pi + 1e-12, hi = n * std::numbers::pi + std::numbers::pi / 2 - 1e-12;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (mid * std::tan(mid) < ratio ? lo : hi) = mid;
    }
    const double exact = 0.5 * (lo + hi) * c / (2 * std::numbers::pi * L);
    // 40 segments: the lumped chain's O(1/N^2) error is 2e-5 on mode 1 and 4e-4 on mode 2.
    EXPECT_NEAR(f[static_cast<std::size_t>(n)] / exact, 1.0, 1e-3) << "mode " << n + 1 << ": " << exact << " Hz";
  }
  // The model as it is: no row faster than the pipe's segments (the top drive loop and the bit's
  // viscous c_b are slow), and the fundamental is listed as an oscillatory mode.
  const auto as_is = modes_at_rest(stick_slip_text(), {});
  double fastest = 0;
  for (const auto& m : as_is) fastest = std::max(fastest, std::abs(m.eigenvalue));
  EXPECT_LT(fastest, 1e3);
  EXPECT_TRUE(std::any_of(as_is.begin(), as_is.end(), [](const Mode& m) {
    return m.kind == ModeKind::Oscillatory && m.frequency_hz > 0.1 && m.frequency_hz < 0.3;
  }));
}

}  // namespace
}  // namespace drillbond
