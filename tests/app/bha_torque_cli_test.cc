// `drillbond bha --wob` with the Bha's drive torque: the sweep's modes are the torque-coupled ones.
// A pinned-pinned shaft under a torque T and a compression P buckles when (T / T_0)^2 + P / P_e = 1,
// T_0 = 2 pi EI / L, P_e = pi^2 EI / L^2 (Greenhill 1883; Ziegler, "Principles of Structural
// Stability", 1968, sec. 2.5): at T = 0.6 T_0 the lowest mode passes through zero at P = 0.64 P_e,
// where without the torque it would still be at sqrt(1 - 0.64) = 0.6 of its unloaded frequency.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<std::vector<double>> read_numbers(const std::filesystem::path& file, std::string& header) {
  std::ifstream in(file);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  std::string line, cell;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    rows.emplace_back();
    while (std::getline(ss, cell, ',')) rows.back().push_back(std::stod(cell));
  }
  return rows;
}

TEST(BhaTorqueCommand, WobSweepCrossesZeroAtTheGreenhillEulerInteraction) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("drillbond_bha_torque_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const double Do = 0.2032, Di = 0.0714, L = 10;
  const double EI = 210e9 * kPi / 64 * (std::pow(Do, 4) - std::pow(Di, 4)), Pe = kPi * kPi * EI / (L * L);
  const double T = 0.6 * 2 * kPi * EI / L, Pcr = Pe * (1 - 0.36);
  char model[1024];
  std::snprintf(model, sizeof model, R"(<model name="greenhill">
  <parameter name="WOB" value="0"/>
  <component id="bha" type="Bha" wob="WOB" torque="%.17g" modes="2" element_length="0.25" include_weight="0"
             hole_diameter="0.3">
    <section length="10" outer_diameter="0.2032" inner_diameter="0.0714"/>
  </component>
</model>
)",
                T);
  std::ofstream(dir / "model.xml") << model;
  char range[128];
  std::snprintf(range, sizeof range, "%.17g:%.17g:2", 0.97 * Pcr, 1.03 * Pcr);
  const std::string cmd = "'" DRILLBOND_BINARY_DIR "/app/drillbond' bha '" + (dir / "model.xml").string() + "' -o '" +
                          (dir / "out").string() + "' --no-plots --rpm 20:250:3 --wob " + range + " >'" +
                          (dir / "log.txt").string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  std::string header;
  const auto rows = read_numbers(dir / "out" / "modes_vs_wob.csv", header);
  ASSERT_EQ(header, "wob_n,mode1_hz,mode2_hz");
  ASSERT_EQ(rows.size(), 2u);
  const double f0 = std::pow(kPi / L, 2) * std::sqrt(EI / (7850 * kPi / 4 * (Do * Do - Di * Di))) / (2 * kPi);
  std::printf("T = 0.6 T0: f1 = %.5f Hz at 0.97 P_cr, %.5f Hz at 1.03 P_cr (untorqued there: %.4f, %.4f Hz)\n",
              rows[0][1], rows[1][1], f0 * std::sqrt(1 - 0.97 * Pcr / Pe), f0 * std::sqrt(1 - 1.03 * Pcr / Pe));
  // Below the interaction curve: positive, well under the untorqued value; above it: statically unstable.
  EXPECT_GT(rows[0][1], 0.0);
  EXPECT_LT(rows[0][1], 0.5 * f0 * std::sqrt(1 - 0.97 * Pcr / Pe));
  EXPECT_LT(rows[1][1], 0.0);
  // The static profile has the out-of-plane column (zero here: no lateral load).
  const auto profile = read_numbers(dir / "out" / "static_profile.csv", header);
  EXPECT_EQ(header, "s_m,deflection_m,slope_rad,moment_n_m,shear_n,axial_force_n,clearance_m,deflection_y_m");
  fs::remove_all(dir);
}

}  // namespace
