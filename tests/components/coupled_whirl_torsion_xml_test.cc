// models/coupled_whirl_torsion.xml (docs/studies/coupled-torsion.md): with span 3 pressed on the wall
// (the `deviated` case) the contact's friction torque is mu F r_c at every sample, and in steady
// rotation the top drive supplies it on top of the bit torque and the pipe's mud torque: the torque
// balance of the rigidly turning string, computed here from the model's parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "sim/integrator.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

TEST(CoupledWhirlTorsion, WallFrictionTorqueLoadsTheTopDrive) {
  const auto run = [](double side) {
    xml::BuildOptions opt;
    opt.overrides = {{"side", side}};
    auto built = xml::load_file(std::string(DRILLBOND_SOURCE_DIR) + "/models/coupled_whirl_torsion.xml", opt);
    auto& m = *built.model;
    const auto column = [&](const std::string& name) {
      const auto it = std::find(built.probe_names.begin(), built.probe_names.end(), name);
      EXPECT_NE(it, built.probe_names.end()) << name;
      return static_cast<std::size_t>(it - built.probe_names.begin());
    };
    const std::size_t motor = column("motor_torque"), tob = column("torque_on_bit"), wall = column("wall_torque3"),
                      F = column("F3"), bit = column("bit_rpm");
    IntegratorSettings s;
    s.method = built.simulation.integrator;
    s.accuracy = built.simulation.accuracy;
    s.t_end = 16.0;
    s.dt_out = built.simulation.dt_out;
    std::vector<double> y(m.probe_count());
    std::map<std::string, double> mean{{"motor", 0}, {"tob", 0}, {"wall", 0}, {"rpm", 0}};
    double worst_law = 0, n = 0;
    const RunOutcome out = integrate(m, s, [&](double t, const double* x) {
      m.sample_outputs(t, x, y.data());
      if (t < 10.0) return true;
      // Friction torque of the wall on the collar once it rests on the wall: mu_w F r_c, its surface
      // sliding at r_c Omega (0.64 m/s), far above the regularisation speed.
      worst_law = std::max(worst_law, std::fabs(y[wall] - 0.3 * y[F] * 0.1016));
      mean["motor"] += y[motor];
      mean["tob"] += y[tob];
      mean["wall"] += y[wall];
      mean["rpm"] += y[bit];
      ++n;
      return true;
    });
    EXPECT_EQ(out.reason, StopReason::Completed) << out.message;
    EXPECT_LT(worst_law, 1e-6 * 0.3 * 20e3 * 0.1016);
    for (auto& [k, v] : mean) v /= n;
    return mean;
  };
  const auto free = run(0.0), pressed = run(16.7e3);
  // Steady rotation at 60 rpm: motor torque = TOB + mud torque c' L Omega + wall torque.
  const double omega = 2 * std::numbers::pi * 60 / 60, mud = 0.05 * 1000 * omega;
  const double tob = 0.3 * 100e3 * 0.1556 + 50 * omega;  // mu_b WOB R_b tanh(large) + c_b Omega
  EXPECT_NEAR(free.at("rpm"), 60.0, 0.1);
  EXPECT_NEAR(free.at("tob"), tob, 1e-3 * tob);
  EXPECT_NEAR(free.at("wall"), 0.0, 1e-12);
  EXPECT_NEAR(free.at("motor"), tob + mud, 2e-3 * tob);
  EXPECT_GT(pressed.at("wall"), 100.0) << "span 3 rubs the wall";
  EXPECT_NEAR(pressed.at("motor") - free.at("motor"), pressed.at("wall"), 0.02 * pressed.at("wall"));
}

}  // namespace
}  // namespace drillbond
