// Sweeps skip the per-sample energy audit (nothing in a sweep reads it): RunOptions::energy_audit off.
// The model keeps the audit's quadrature states, so the run is the same bit for bit; `simulate`
// (RunOptions' default) still audits and warns.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "app/run.h"
#include "app/sweep.h"
#include "xml/model_file.h"

namespace fs = std::filesystem;
namespace db = drillbond;

namespace {

// A C whose stiffness grows in time, e = (1 + a t) q, discharging through R = 1 from q(0) = 1:
// q(t) = exp(-(t + a t^2/2)). The energy (1 + a t) q^2/2 changes by (a/2) q^2 more than the port
// power, which the audit reports as a residual: r(t) = int_0^t (a/2) q^2 ds.
const char* kAuditSkipModel = R"(<model name="tv">
  <parameter name="a" value="1"/>
  <element id="k" type="C" effort="(1+a*t)*q" q0="1"/>
  <element id="r" type="R" resistance="1"/>
  <element id="j" type="1"/>
  <bond from="j" to="k"/><bond from="j" to="r"/>
  <probe name="x" element="k" quantity="state"/>
  <simulation t_end="1" dt_out="0.01" accuracy="1e-10"/>
</model>
)";

// The audit's largest relative residual over the outputs, by quadrature of the closed form (the
// scale is the largest stored or dissipated energy so far; dissipated = int (1 + a s)^2 q^2 ds).
double audit_skip_expected_residual(double a) {
  const int n = 20000;
  const double h = 1.0 / n;
  auto q2 = [&](double s) { return std::exp(-2 * (s + a * s * s / 2)); };
  double residual = 0, dissipated = 0, scale = 0.5, worst = 0, next_out = 0;
  for (int i = 0; i <= n; ++i) {
    const double s = i * h;
    if (i > 0) {
      const double s0 = s - h;
      residual += h / 2 * (a / 2 * q2(s0) + a / 2 * q2(s));
      dissipated += h / 2 * ((1 + a * s0) * (1 + a * s0) * q2(s0) + (1 + a * s) * (1 + a * s) * q2(s));
    }
    scale = std::max({scale, (1 + a * s) * q2(s) / 2, dissipated});
    if (s + 1e-12 >= next_out) {
      worst = std::max(worst, residual / scale);
      next_out += 0.01;
    }
  }
  return worst;
}

db::app::RunReport audit_skip_run(double a, bool audit) {
  db::app::RunOptions o;
  o.overrides = {{"a", a}};
  o.quiet = true;
  o.energy_audit = audit;
  return db::app::run_model(db::xml::parse_string(kAuditSkipModel, "tv.xml"), o);
}

TEST(EnergyAuditSkip, SameRunBitForBitWithoutTheAudit) {
  const auto on = audit_skip_run(1.0, true), off = audit_skip_run(1.0, false);
  ASSERT_TRUE(on.ok && off.ok) << on.message << off.message;
  EXPECT_EQ(on.stats.steps, off.stats.steps);
  EXPECT_EQ(on.stats.rhs_evaluations, off.stats.rhs_evaluations);
  ASSERT_EQ(on.columns.size(), off.columns.size());
  for (std::size_t c = 0; c < on.columns.size(); ++c) EXPECT_EQ(on.columns[c], off.columns[c]) << on.header[c];
  // x(1) = exp(-(1 + a/2)).
  EXPECT_NEAR(off.columns[1].back(), std::exp(-1.5), 1e-8);
  EXPECT_TRUE(std::isnan(off.max_relative_residual) && std::isnan(off.final_residual));
  EXPECT_TRUE(off.energy_warning.empty());
}

TEST(EnergyAuditSkip, RunModelStillAuditsAndWarnsByDefault) {
  for (const double a : {1.0, 0.0}) {
    const auto r = audit_skip_run(a, true);
    const double expected = audit_skip_expected_residual(a);
    EXPECT_NEAR(r.max_relative_residual, expected, 1e-3 * expected + 1e-7) << "a = " << a;
    EXPECT_EQ(!r.energy_warning.empty(), expected > db::app::kEnergyAuditWarning) << "a = " << a;
  }
  EXPECT_GT(audit_skip_expected_residual(1.0), 0.1);  // the a = 1 case is well above the 1 % threshold
}

TEST(EnergyAuditSkip, RefusedWithAnOutputFolder) {
  db::app::RunOptions o;
  o.quiet = true;
  o.energy_audit = false;
  o.out_dir = (fs::temp_directory_path() / ("audit_skip_" + std::to_string(::getpid()))).string();
  EXPECT_THROW(db::app::run_model(db::xml::parse_string(kAuditSkipModel, "tv.xml"), o), std::invalid_argument);
  EXPECT_FALSE(fs::exists(o.out_dir));  // refused before the folder is made
}

// A simulate sweep's cells (which skip the audit) equal the metrics of audited runs of its points.
TEST(EnergyAuditSkip, SweepMetricsEqualAuditedRuns) {
  const fs::path dir = fs::temp_directory_path() / ("audit_skip_sweep_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "tv.xml";
  std::ofstream(file) << kAuditSkipModel;
  db::app::SweepOptions so;
  so.model = file.string();
  so.out_dir = (dir / "out").string();
  so.analysis = "simulate";
  db::app::SweepRange r;
  r.name = "a";
  r.start = 0;
  r.stop = 1;
  r.count = 3;
  so.ranges = {r};
  so.metrics = {{"peak", "max_abs(x)"}, {"end", "final(x)"}};
  so.quiet = true;
  const db::app::SweepPlan plan(so);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto point = plan.compute(i, nullptr);
    ASSERT_TRUE(point.has_value());
    const double a = r.value(i);
    const auto audited = audit_skip_run(a, true);
    ASSERT_EQ(point->y.size(), 2u);
    EXPECT_EQ(point->y[0], db::app::evaluate_metric(audited, "max_abs(x)")) << "a = " << a;
    EXPECT_EQ(point->y[1], db::app::evaluate_metric(audited, "final(x)")) << "a = " << a;
    EXPECT_NEAR(point->y[1], std::exp(-(1 + a / 2)), 1e-8) << "a = " << a;
    EXPECT_EQ(point->cells.at(5), std::to_string(audited.stats.steps)) << "a = " << a;  // point, a, peak, end, status
  }
  fs::remove_all(dir);
}

}  // namespace
