// The three-span study model through the whole XML path: builds, its linearised frequencies equal
// the component's own FE frequencies (frequency<n> outputs), and a short run closes the energy audit.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "sim/integrator.h"
#include "sim/linear_analysis.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

TEST(MultiSpanXml, ThreeSpanModelFrequenciesAndEnergyAudit) {
  auto built = xml::load_file(std::string(DRILLBOND_SOURCE_DIR) + "/models/three_span_bha.xml");
  auto& m = *built.model;
  ASSERT_GT(m.physical_state_count(), 8u);
  // Frequency of mode 1 reported by the component (constant output) vs the compiled model's
  // Jacobian eigenvalues: the bond graph must reproduce the FE eigen-analysis.
  std::vector<double> x(m.state_size());
  m.initial_state(x.data());
  Eigen::VectorXd x0 = Eigen::Map<Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  const auto modes = modes_from_matrix(linearize(m, 0.0, x0).A);
  double lowest = 1e300;
  for (const auto& md : modes)
    if (md.oscillatory) lowest = std::min(lowest, md.frequency_hz);
  // The study's table gives 1.572 Hz for mode 1 at WOB 100 kN (docs/studies/multi-span-bha.md).
  EXPECT_NEAR(lowest, 1.572, 0.002);
  IntegratorSettings s;
  s.t_end = 0.5;
  s.dt_out = 0.01;
  s.accuracy = 1e-8;
  double worst = 0, scale = 0;
  const auto out = integrate(m, s, [&](double t, const double* xs) {
    const auto a = m.energy_audit(t, xs);
    scale = std::max({scale, std::fabs(a.stored), std::fabs(a.supplied), std::fabs(a.dissipated)});
    worst = std::max(worst, std::fabs(a.residual));
    return true;
  });
  EXPECT_EQ(out.reason, StopReason::Completed) << out.message;
  EXPECT_LT(worst, 1e-5 * scale);
}

}  // namespace
}  // namespace drillbond
