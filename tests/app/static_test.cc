// Static equilibrium of whole models (app/static_state.h) against closed forms written here.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "app/run.h"
#include "app/static_state.h"
#include "xml/model_file.h"

namespace drillbond::app {
namespace {

constexpr double kG = 9.80665;  // standard gravity, as the profile uses
constexpr double kPi = std::numbers::pi;

double tube_area(double od, double id) { return kPi / 4 * (od * od - id * id); }

StaticReport static_of(const std::string& xml, double mud_density) {
  auto built = xml::load_string(xml);
  auto solution = solve_model_static(built, {});
  return static_report(built, std::move(solution), mud_density);
}

const StaticReaction& reaction(const StaticReport& r, const std::string& name) {
  for (const auto& x : r.reactions)
    if (x.name == name) return x;
  throw std::runtime_error("no reaction " + name);
}

TEST(StaticProfile, HangingRodInMudCarriesItsBuoyedWeightAndStretchesByTheTrueForce) {
  // One rod of length L hanging from the hook, free at the bottom, in mud of density rho_m (inside and out):
  //   hook load = (rho - rho_m) g A L,   T_true(z) = rho g A (L - z) - rho_m g L A,
  //   stretch = int T_true / (E A) dz = (g / E) (rho L^2 / 2 - rho_m L^2).
  const double L = 800, od = 0.127, id = 0.1086, rho = 7850, E = 207e9, rho_m = 1300;
  const StaticReport r = static_of(R"(<model name="hanging">
  <component id="hoist" type="HoistingSpring" stiffness="5e7" damping="1e5"/>
  <component id="pipe" type="AxialRod" length="800" youngs_modulus="207e9" density="7850" outer_diameter="0.127"
             inner_diameter="0.1086" segments="40"/>
  <connect from="hoist.port" to="pipe.top"/>
</model>)",
                                   rho_m);
  const double A = tube_area(od, id);
  EXPECT_NEAR(r.hook_load_n, (rho - rho_m) * kG * A * L, 1e-10 * rho * kG * A * L);
  const double stretch = kG / E * (rho * L * L / 2 - rho_m * L * L);
  EXPECT_NEAR(r.stretch_m, stretch, 1e-9 * std::fabs(stretch));
  EXPECT_NEAR(r.profile.back().true_tension_n, -rho_m * kG * L * A, 1e-6);  // pressure on the end area
  EXPECT_EQ(r.neutral_above_bit_m, 0.0);                                    // no WOB: tension down to the free end
}

const char* kStringWithBit = R"(<model name="string">
  <component id="hoist" type="HoistingSpring" stiffness="5e7" damping="1e5"/>
  <component id="pipe" type="AxialRod" length="2000" youngs_modulus="207e9" density="7850" outer_diameter="0.127"
             inner_diameter="0.1086" segments="50"/>
  <component id="ss" type="ShockSub" stiffness="5e6" damping="2e4"/>
  <component id="collars" type="AxialRod" length="180" youngs_modulus="207e9" density="7850"
             outer_diameter="0.2032" inner_diameter="0.0714" segments="18"/>
  <component id="rock" type="BitRock" wob="120e3" rock_stiffness="5e8" rock_damping="1e5"/>
  <connect from="hoist.port" to="pipe.top"/>
  <connect from="pipe.bottom" to="ss.top"/>
  <connect from="ss.bottom" to="collars.top"/>
  <connect from="collars.bottom" to="rock.bit"/>
</model>)";

TEST(StaticProfile, HookLoadIsBuoyedWeightMinusWobAndTheNeutralPointSitsWobOverUnitWeightAboveTheBit) {
  const double rho = 7850, rho_m = 1200, wob = 120e3, L1 = 2000, L2 = 180, D = L1 + L2;
  const double A1 = tube_area(0.127, 0.1086), A2 = tube_area(0.2032, 0.0714);
  const double w1 = (rho - rho_m) * kG * A1, w2 = (rho - rho_m) * kG * A2;  // buoyed weight per length
  const StaticReport r = static_of(kStringWithBit, rho_m);
  ASSERT_TRUE(r.solution.converged);
  EXPECT_NEAR(r.buoyed_weight_n, w1 * L1 + w2 * L2, 1e-9 * (w1 * L1 + w2 * L2));
  EXPECT_NEAR(r.hook_load_n, w1 * L1 + w2 * L2 - wob, 1e-9 * (w1 * L1 + w2 * L2));
  ASSERT_LT(wob / w2, L2);  // the neutral point is in the collars
  EXPECT_NEAR(r.neutral_above_bit_m, wob / w2, 1e-9 * wob / w2);
  EXPECT_EQ(r.neutral_component, "collars");
  // Effective tension linear in depth in each section; true = effective - rho_m g z A.
  ASSERT_EQ(r.profile.size(), 51u + 19u);
  for (const auto& p : r.profile) {
    const bool in_collars = p.component == "collars";
    const double eff = in_collars ? -wob + w2 * (D - p.depth_m) : -wob + w2 * L2 + w1 * (L1 - p.depth_m);
    EXPECT_NEAR(p.effective_tension_n, eff, 1e-9 * w1 * L1) << p.component << " at " << p.depth_m;
    EXPECT_NEAR(p.true_tension_n, eff - rho_m * kG * p.depth_m * (in_collars ? A2 : A1), 1e-9 * w1 * L1);
  }
  // The rock carries the WOB at the static state; the sub carries no extra force.
  EXPECT_NEAR(reaction(r, "rock").axial_force_n, wob, 1e-9 * wob);
  EXPECT_NEAR(reaction(r, "ss").position_m, L1, 1e-12);
  EXPECT_NEAR(reaction(r, "rock").position_m, D, 1e-12);
}

// The study's string (models/vibration_assisted_drilling.xml) from the rig floor down: 2000 m of 5 in x
// 4.276 in pipe, 120 m of 8 in x 2-13/16 in collars, the sub, its 3 m housing, the tool, and the 28 m BHA of
// the same collar (a Bha list with axial DOFs) on the bit. Hook load = buoyed weight of all of it - WOB,
// with the mud the model declares; the BHA is the bottom 28 m of the profile.
TEST(StaticProfile, StudyHookLoadCountsTheBhaBelowTheToolAsPartOfTheString) {
  auto built = xml::load_file(std::string(DRILLBOND_SOURCE_DIR) + "/models/vibration_assisted_drilling.xml");
  const double rho = 7850, rho_m = 1200, wob = 100e3, in = 0.0254;
  ASSERT_EQ(built.parameters.at("mud_density"), rho_m);  // the name `drillbond static` takes its buoyancy from
  const double w_dp = (rho - rho_m) * kG * tube_area(5 * in, 4.276 * in);
  const double w_dc = (rho - rho_m) * kG * tube_area(8 * in, 2.8125 * in);
  const double weight = w_dp * 2000 + w_dc * (120 + 3 + 28), depth = 2000 + 120 + 3 + 28;
  auto solution = solve_model_static(built, {});
  // The model is written about its static state (every part works about it), and with the rock profile,
  // the tool and the unbalance at their means (0) that is the equilibrium: the solve stays at the start.
  const Eigen::VectorXd x0 = initial_state_vector(*built.model);
  EXPECT_EQ(solution.iterations, 0);
  for (Eigen::Index i = 0; i < x0.size(); ++i)
    EXPECT_NEAR(solution.x[i], x0[i], 1e-9 * std::max(1.0, std::fabs(x0[i]))) << built.model->state_name(i);
  const StaticReport r = static_report(built, std::move(solution), rho_m);
  EXPECT_NEAR(r.string_length_m, depth, 1e-9 * depth);
  EXPECT_NEAR(r.buoyed_weight_n, weight, 1e-9 * weight);
  EXPECT_NEAR(r.hook_load_n, weight - wob, 1e-6 * weight);
  EXPECT_NEAR(r.neutral_above_bit_m, wob / w_dc, 1e-6 * wob / w_dc);  // 54 m: in the collars above the sub
  EXPECT_EQ(r.profile.back().component, "bha");
  EXPECT_NEAR(r.profile.back().depth_m, depth, 1e-9 * depth);
  EXPECT_NEAR(r.profile.back().effective_tension_n, -wob, 1e-6 * wob);
  // True force at the bit: the mud pressure on the collar's steel area adds to the compression.
  EXPECT_NEAR(r.profile.back().true_tension_n, -wob - rho_m * kG * depth * tube_area(8 * in, 2.8125 * in), 1e-6 * wob);
  for (const auto& p : r.profile) {
    if (p.component == "bha") {
      EXPECT_NEAR(p.effective_tension_n, -wob + w_dc * (depth - p.depth_m), 1e-6 * wob) << p.depth_m;
    }
  }
}

// A ModalBeamSpan with axial DOFs hung below a rod on the rock: its 12 m of 8 in collar are part of the
// string (buoyed weight, pressure on its steel area), whatever axial_load its modes are built at.
TEST(StaticProfile, ModalBeamSpanWithAxialDofsIsAPieceOfTheString) {
  const double rho = 7850, rho_m = 1300, wob = 50e3, L1 = 500, L2 = 12;
  const double w1 = (rho - rho_m) * kG * tube_area(0.127, 0.1086), A2 = tube_area(0.2032, 0.0714);
  const double w2 = (rho - rho_m) * kG * A2;
  const StaticReport r = static_of(R"(<model name="rod_span">
  <component id="hoist" type="HoistingSpring" stiffness="5e7" damping="1e5"/>
  <component id="pipe" type="AxialRod" length="500" youngs_modulus="207e9" density="7850" outer_diameter="0.127"
             inner_diameter="0.1086" segments="20"/>
  <component id="span" type="ModalBeamSpan" length="12" youngs_modulus="207e9" density="7850" outer_diameter="0.2032"
             inner_diameter="0.0714" modes="3" axial_load="50e3" axial_segments="4" end_prestress="1"/>
  <component id="rock" type="BitRock" wob="50e3" rock_stiffness="5e8" rock_damping="1e5"/>
  <connect from="hoist.port" to="pipe.top"/>
  <connect from="pipe.bottom" to="span.top"/>
  <connect from="span.bottom" to="rock.bit"/>
</model>)",
                                   rho_m);
  EXPECT_NEAR(r.string_length_m, L1 + L2, 1e-12);
  EXPECT_NEAR(r.hook_load_n, w1 * L1 + w2 * L2 - wob, 1e-9 * w1 * L1);
  ASSERT_EQ(r.profile.size(), 21u + 5u);
  for (std::size_t i = 21; i < r.profile.size(); ++i) {
    const auto& p = r.profile[i];
    EXPECT_EQ(p.component, "span");
    EXPECT_NEAR(p.depth_m, L1 + 3.0 * static_cast<double>(i - 21), 1e-9);
    EXPECT_NEAR(p.effective_tension_n, -wob + w2 * (L1 + L2 - p.depth_m), 1e-9 * wob);
    EXPECT_NEAR(p.true_tension_n, p.effective_tension_n - rho_m * kG * p.depth_m * A2, 1e-9 * wob);
  }
}

// The same string with its 12 m collar written as a Bha tool list (two sections of different
// density): the list's buoyed weight, section by section, enters the hook load and the profile.
TEST(StaticProfile, BhaWithAxialDofsIsAPieceOfTheString) {
  const double rho = 7850, rho_m = 1300, wob = 50e3, L1 = 500, rho_heavy = 9000;
  const double w1 = (rho - rho_m) * kG * tube_area(0.127, 0.1086), A2 = tube_area(0.2032, 0.0714);
  const double w_low = (rho_heavy - rho_m) * kG * A2, w_up = (rho - rho_m) * kG * A2;  // 4 m heavy, 8 m steel
  const StaticReport r = static_of(R"(<model name="rod_bha">
  <component id="hoist" type="HoistingSpring" stiffness="5e7" damping="1e5"/>
  <component id="pipe" type="AxialRod" length="500" youngs_modulus="207e9" density="7850" outer_diameter="0.127"
             inner_diameter="0.1086" segments="20"/>
  <component id="bha" type="Bha" planes="1" modes="3" wob="50e3" hole_diameter="0.25" element_length="0.5"
             axial_segments="3" end_prestress="1">
    <bit diameter="0.25" condition="pinned"/>
    <section name="heavy" length="4" outer_diameter="0.2032" inner_diameter="0.0714" youngs_modulus="207e9"
             density="9000"/>
    <section name="collar" length="8" outer_diameter="0.2032" inner_diameter="0.0714" youngs_modulus="207e9"
             density="7850"/>
    <top condition="pinned"/>
  </component>
  <component id="rock" type="BitRock" wob="50e3" rock_stiffness="5e8" rock_damping="1e5"/>
  <connect from="hoist.port" to="pipe.top"/>
  <connect from="pipe.bottom" to="bha.top"/>
  <connect from="bha.bottom" to="rock.bit"/>
</model>)",
                                   rho_m);
  EXPECT_NEAR(r.string_length_m, L1 + 12, 1e-12);
  EXPECT_NEAR(r.hook_load_n, w1 * L1 + w_low * 4 + w_up * 8 - wob, 1e-9 * w1 * L1);
  ASSERT_EQ(r.profile.size(), 21u + 4u);
  for (std::size_t i = 21; i < r.profile.size(); ++i) {
    const auto& p = r.profile[i];
    EXPECT_EQ(p.component, "bha");
    EXPECT_NEAR(p.depth_m, L1 + 4.0 * static_cast<double>(i - 21), 1e-9);
    const double below = L1 + 12 - p.depth_m;  // length below the node
    const double weight_below = below <= 4 ? w_low * below : w_low * 4 + w_up * (below - 4);
    EXPECT_NEAR(p.effective_tension_n, -wob + weight_below, 1e-9 * wob) << p.depth_m;
  }
}

// A mass on a spring driven by F(t) = F0 + F1 cos(w t) (VibrationTool, phase pi/2): the static state is
// the mean's, x* = F0 / k, not the t = 0 value (F0 + F1) / k. Started there, the undamped motion is
//   x(t) = F0 / k + F1 / (k - m w^2) (cos w t - cos wn t),   wn^2 = k / m,
// (x(0) = F0 / k, v(0) = 0) with no free oscillation of the size F1 / k a start at (F0 + F1) / k adds.
TEST(StaticStart, HarmonicSourceStandsAtItsMeanAndTheRunFromThereIsTheClosedForm) {
  const double m = 2, k = 800, F0 = 100, F1 = 30, w = 7;
  const std::string xml = R"xml(<model name="driven_oscillator">
  <component id="drive" type="VibrationTool" mean_force="100" amplitude="30" frequency="7/(2*pi)" phase="pi/2"/>
  <element id="mass" type="I" inertance="2"/>
  <element id="spring" type="C" compliance="1/800"/>
  <element id="j" type="1"/>
  <connect from="drive.port" to="j"/> <bond from="j" to="mass"/> <bond from="j" to="spring"/>
  <probe name="x" element="spring" quantity="state"/>
  <simulation t_end="3" dt_out="1e-3" integrator="dopri5" accuracy="1e-10" start="static"/>
</model>)xml";
  auto built = xml::load_string(xml);
  const StaticSolution s = solve_model_static(built, {});
  const auto& names = built.model->states();
  std::size_t q = names.size();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (built.model->state_name(i).find("spring") != std::string::npos) q = i;
  ASSERT_LT(q, names.size());
  EXPECT_NEAR(s.x[static_cast<Eigen::Index>(q)], F0 / k, 1e-12);
  RunOptions o;
  o.quiet = true;
  const auto run = run_model(xml::parse_string(xml), o);
  ASSERT_TRUE(run.ok) << run.message;
  const double wn = std::sqrt(k / m);
  double worst = 0;
  for (std::size_t i = 0; i < run.columns[0].size(); ++i) {
    const double t = run.columns[0][i];
    const double exact = F0 / k + F1 / (k - m * w * w) * (std::cos(w * t) - std::cos(wn * t));
    worst = std::max(worst, std::fabs(run.columns[1][i] - exact));
  }
  EXPECT_LT(worst, 1e-7 * F0 / k);
}

TEST(StaticStart, ShockSubPreStrokeSettlesToTheSeriesForceAndTheStaticStartShowsNoTransient) {
  // A sub started with stroke s0 between the hook and the rock (both fixed to ground): every spring in
  // series carries one force N, and the total stretch is kept: N = s0 / sum(1/k_i), stroke = N / k_ss.
  std::string xml = kStringWithBit;
  xml.replace(xml.find("damping=\"2e4\""), 13, "damping=\"2e4\" initial_stroke=\"5e-3\"");
  xml.replace(xml.find("</model>"), 8, R"(<probe name="v_bit" component="collars" output="bottom.velocity"/>
  <probe name="stroke" component="ss" output="stroke"/>
  <simulation t_end="1" dt_out="2e-3" integrator="cvode-bdf" accuracy="1e-9" START/>
</model>)");
  const double E = 207e9, s0 = 5e-3, k_ss = 5e6;
  const double flex =
      1 / 5e7 + 2000 / (E * tube_area(0.127, 0.1086)) + 1 / k_ss + 180 / (E * tube_area(0.2032, 0.0714)) + 1 / 5e8;
  const double stroke = s0 / flex / k_ss;

  std::string initial = xml, fixed = xml;
  initial.replace(initial.find("START"), 5, "");
  fixed.replace(fixed.find("START"), 5, "start=\"static\"");
  RunOptions o;
  o.quiet = true;
  const auto from_initial = run_model(xml::parse_string(initial), o);
  const auto from_static = run_model(xml::parse_string(fixed), o);
  ASSERT_TRUE(from_initial.ok) << from_initial.message;
  ASSERT_TRUE(from_static.ok) << from_static.message;
  const auto max_abs = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::fabs(x));
    return m;
  };
  // Release transient: the sub's spring force 25 kN accelerates the collars (~5 t) from rest.
  EXPECT_GT(max_abs(from_initial.columns[1]), 1e-3);
  EXPECT_LT(max_abs(from_static.columns[1]), 1e-9);
  EXPECT_NEAR(from_static.columns[2].front(), stroke, 1e-9 * s0);
  EXPECT_NEAR(from_static.columns[2].back(), stroke, 1e-8 * s0);
}

TEST(StaticContact, SimplySupportedSpanWithAMidspanLoadRestsOnTheWallWithTheBeamFormulaForce) {
  // Pinned-pinned span, load P at midspan, linear wall (stiffness K) at clearance c there. Free midspan
  // deflection P L^3 / (48 EI) > c, so the wall takes R with (P - R) L^3 / (48 EI) = c + R / K.
  const double L = 10, E = 210e9, od = 0.2032, id = 0.0714, P = 2500, c = 1e-3, K = 1e6;
  const double EI = E * kPi / 64 * (std::pow(od, 4) - std::pow(id, 4));
  const double f = L * L * L / (48 * EI);
  const double R = (P * f - c) / (f + 1 / K);
  ASSERT_GT(P * f, 2 * c);  // the free span would go well past the wall
  ASSERT_LT(P * f, 4 * c);  // and the wall is soft enough that the beam flexibility f sets R
  const StaticReport r = static_of(R"(<model name="span_on_wall">
  <component id="span" type="ModalBeamSpan" length="10" youngs_modulus="210e9" density="7850"
             outer_diameter="0.2032" inner_diameter="0.0714" modes="41" damping_ratio="0.02">
    <point name="mid" x="5"/>
  </component>
  <element id="load" type="Se" value="2500"/>
  <component id="wall" type="WellboreContact" clearance="1e-3" stiffness="1e6" exponent="1"/>
  <connect from="load" to="span.mid"/>
  <connect from="wall.port" to="span.mid"/>
</model>)",
                                   0.0);
  // Modal truncation: the 21 odd modes kept miss sum_{n > 41, odd} n^-4 / (pi^4 / 96) ~ 5e-6 of f.
  EXPECT_NEAR(reaction(r, "wall").side_force_n, R, 1e-4 * R);
  EXPECT_NEAR(reaction(r, "wall").position_m, 5.0, 1e-12);
  EXPECT_NEAR(reaction(r, "wall").displacement_m, R / K, 1e-4 * R / K);
}

TEST(StaticContact, TwoSpanBhaCentreStabilizerTakesElevenSixteenthsOfASpanLoad) {
  // Continuous beam over two equal spans (pins at the bit, the stabilizer and the top), load P at the
  // middle of the lower span: the centre support takes 11 P / 16 (three-moment equation).
  const double P = 1e4;
  const StaticReport r = static_of(R"(<model name="two_span">
  <component id="bha" type="MultiSpanBha" section1_length="20" section1_outer_diameter="0.2032"
             section1_inner_diameter="0.0714" stabilizer1_position="10" include_weight="0" planes="1" modes="30"
             elements_per_span="40">
    <point name="load" x="5"/>
  </component>
  <element id="f" type="Se" value="1e4"/>
  <connect from="f" to="bha.load"/>
</model>)",
                                   0.0);
  EXPECT_NEAR(reaction(r, "bha.stabilizer1").side_force_n, 11 * P / 16, 1e-3 * P);
  EXPECT_NEAR(reaction(r, "bha.stabilizer1").position_m, 10.0, 1e-12);
}

// The command line: a model with no equilibrium exits 3, names the state, and leaves an earlier CSV alone;
// a solvable one writes the reactions CSV with the documented header.
TEST(StaticCommand, NoEquilibriumExitsThreeAndKeepsTheEarlierCsv) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("drillbond_static_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  };
  const auto run = [&](const std::string& args) {
    const std::string cmd = "'" DRILLBOND_BINARY_DIR "/app/drillbond' static " + args + " >'" +
                            (dir / "out.txt").string() + "' 2>'" + (dir / "err.txt").string() + "'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  // A mass pushed by a constant force with nothing to hold it.
  const std::string runaway = write("runaway.xml", R"(<model name="runaway">
  <element id="push" type="Se" value="10"/>
  <element id="mass" type="I" inertance="2"/>
  <element id="j" type="1"/>
  <bond from="push" to="j"/> <bond from="j" to="mass"/>
</model>)");
  const std::string csv = (dir / "reactions.csv").string();
  write("reactions.csv", "earlier results\n");
  EXPECT_EQ(run("'" + runaway + "' --csv '" + csv + "'"), 3);
  EXPECT_NE(slurp(dir / "err.txt").find("'mass'"), std::string::npos) << slurp(dir / "err.txt");
  EXPECT_EQ(slurp(csv), "earlier results\n");

  const std::string string_model = write("string.xml", kStringWithBit);
  EXPECT_EQ(run("'" + string_model + "' --csv '" + csv + "'"), 0) << slurp(dir / "err.txt");
  const std::string table = slurp(csv);
  EXPECT_EQ(table.substr(0, table.find('\n')), "name,position_m,side_force_n,axial_force_n,displacement_m");
  EXPECT_NE(table.find("\nrock,2180,,"), std::string::npos) << table;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace drillbond::app
