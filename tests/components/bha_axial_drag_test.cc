// Bha with axial DOFs (axial_segments, end_prestress, ports top / bottom) and distributed mud drag,
// the parts it shares with MultiSpanBha (components/axial_lateral_coupling.h, components/mud_drag.h):
// - physics, references written here: at rest between parts that work about the static state, every
//   axial segment carries the effective compression WOB - (buoyed weight below its middle), each
//   section with its own density and a lumped item's buoyed weight (Lubinski 1950's effective force);
//   the free decay of a pinned-pinned mode under viscous drag c_v per length, sigma = c_v / (2 mu)
//   (Rao, "Mechanical Vibrations", 2.6); the axial chain's frequencies with a lumped item, from the
//   chain's own stiffness and mass matrices assembled here;
// - consistency: the vibration-assisted study's BHA written as a Bha list
//   (data/study_bha_list.xml) gives the modes and the coupled response of its MultiSpanBha
//   (data/study_bha_multispan.xml), each swapped into models/vibration_assisted_drilling.xml.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "components/bha.h"
#include "components/multi_span_bha.h"
#include "sim/integrator.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.80665;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const components::Component& component(const xml::BuiltModel& b, const std::string& id) {
  for (const auto& c : b.components)
    if (c->id() == id) return *c;
  throw std::runtime_error("no component " + id);
}

// The study with its component 'bha' replaced by the fixture's (the fixture's comment dropped).
std::string study_with(const std::string& fixture) {
  const std::string dir = std::string(DRILLBOND_SOURCE_DIR);
  std::string study = read_text(dir + "/models/vibration_assisted_drilling.xml");
  const std::string block = read_text(dir + "/tests/components/data/" + fixture);
  const std::string open = "<component id=\"bha\"", close = "</component>";
  const auto a = study.find(open), b = study.find(close, a);
  const auto fa = block.find(open), fb = block.find(close, fa);
  EXPECT_NE(a, std::string::npos);
  EXPECT_NE(fa, std::string::npos);
  return study.substr(0, a) + block.substr(fa, fb + close.size() - fa) + study.substr(b + close.size());
}

// Probe histories of a dopri5 run, [probe][sample].
std::vector<std::vector<double>> run_probes(CompiledModel& m, double t_end, double dt) {
  IntegratorSettings s;
  s.method = "dopri5";
  s.accuracy = 1e-9;
  s.t_end = t_end;
  s.dt_out = dt;
  std::vector<std::vector<double>> out(m.probe_count());
  std::vector<double> y(m.probe_count());
  const auto r = integrate(m, s, [&](double t, const double* x) {
    m.sample_outputs(t, x, y.data());
    for (std::size_t k = 0; k < y.size(); ++k) out[k].push_back(y[k]);
    return true;
  });
  EXPECT_EQ(r.reason, StopReason::Completed) << r.message;
  return out;
}

TEST(BhaAxialDrag, StudyBhaAsAToolListGivesTheModesOfItsMultiSpanBha) {
  const auto numbered = xml::load_string(study_with("study_bha_multispan.xml"));
  const auto list = xml::load_string(study_with("study_bha_list.xml"));
  const auto& msb = dynamic_cast<const components::MultiSpanBha&>(component(numbered, "bha"));
  const auto& bha = dynamic_cast<const components::Bha&>(component(list, "bha"));
  ASSERT_EQ(msb.modes(), bha.modes());
  ASSERT_TRUE(bha.axial());
  EXPECT_EQ(bha.axial()->segments(), 6u);
  // The meshes differ (20 elements per span, 0.9 m in span 3, against 0.25 m elements): Hermite elements
  // converge as h^4, so the frequencies agree to the coarser mesh's error (1.0e-4 at mode 5).
  for (std::size_t n = 1; n <= msb.modes(); ++n)
    EXPECT_NEAR(bha.frequency(n), msb.frequency(n), 2e-4 * msb.frequency(n)) << "mode " << n;
  EXPECT_EQ(numbered.model->physical_state_count(), list.model->physical_state_count());
}

TEST(BhaAxialDrag, StudyBhaAsAToolListGivesTheCoupledResponseOfItsMultiSpanBha) {
  auto numbered = xml::load_string(study_with("study_bha_multispan.xml"));
  auto list = xml::load_string(study_with("study_bha_list.xml"));
  ASSERT_EQ(numbered.probe_names, list.probe_names);
  const auto a = run_probes(*numbered.model, 0.3, 0.005), b = run_probes(*list.model, 0.3, 0.005);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].size(), b[k].size());
    double range = 0, worst = 0;
    for (std::size_t i = 0; i < a[k].size(); ++i) {
      range = std::max(range, std::fabs(a[k][i] - a[k][0]));
      worst = std::max(worst, std::fabs(a[k][i] - b[k][i]));
    }
    // Against the motion about the start (a constant like the static axial force is not the response).
    EXPECT_LE(worst, 5e-4 * range + 1e-12 * std::fabs(a[k][0])) << numbered.probe_names[k];
    std::printf("%-12s largest difference %.3g of the range %.4g\n", numbered.probe_names[k].c_str(),
                range > 0 ? worst / range : 0.0, range);
  }
}

// Two sections of their own density (steel collar, non-magnetic collar), a lumped MWD and a stabilizer,
// 4 axial segments held between two unstrained springs: the BHA starts and stays at rest, and segment
// k (from the top, s = L down to 0 in equal parts) carries WOB - (buoyed weight below its middle).
TEST(BhaAxialDrag, SegmentForcesAtRestAreWobMinusTheBuoyedWeightBelow) {
  const double L1 = 12, L2 = 12, Do = 0.2032, Di = 0.0714, wob = 80e3, rho_m = 1200, rho2 = 8000, m_mwd = 300;
  auto built = xml::load_string(R"(<model name="m">
  <element id="above" type="C" compliance="1e-8" q0="0"/>
  <element id="below" type="C" compliance="2e-9" q0="0"/>
  <component id="bha" type="Bha" wob="80e3" mud_density="1200" planes="2" modes="3" element_length="0.5"
             axial_segments="4" end_prestress="1">
    <section name="collar" length="12" outer_diameter="0.2032" inner_diameter="0.0714"/>
    <mass name="mwd" mass="300"/>
    <stabilizer name="stab"/>
    <point name="p" x="6"/>
    <section name="nmdc" length="12" outer_diameter="0.2032" inner_diameter="0.0714" density="8000"
             youngs_modulus="190e9"/>
  </component>
  <connect from="above" to="bha.top"/>
  <connect from="below" to="bha.bottom"/>
  <probe name="F1" component="bha" output="segment1.force"/>
  <probe name="F2" component="bha" output="segment2.force"/>
  <probe name="F3" component="bha" output="segment3.force"/>
  <probe name="F4" component="bha" output="segment4.force"/>
  <probe name="v_top" component="bha" output="top.velocity"/>
  <probe name="r" component="bha" output="p.radial"/>
  <simulation t_end="0.05" dt_out="1e-3"/>
</model>)");
  const double A = kPi / 4 * (Do * Do - Di * Di);
  const auto buoyed_below = [&](double s) {
    double W = (7850 - rho_m) * kG * A * std::min(s, L1) + (rho2 - rho_m) * kG * A * std::max(0.0, s - L1);
    if (s > L1) W += m_mwd * kG * (1 - rho_m / 7850);
    return W;
  };
  const auto h = run_probes(*built.model, 0.05, 1e-3);
  for (int k = 1; k <= 4; ++k) {
    const double s_mid = L1 + L2 - (k - 0.5) * (L1 + L2) / 4;
    for (double f : h[static_cast<std::size_t>(k - 1)])
      EXPECT_NEAR(f, wob - buoyed_below(s_mid), 1e-9 * wob) << "segment " << k;
  }
  for (double v : h[4]) EXPECT_LT(std::fabs(v), 1e-9);
  for (double r : h[5]) EXPECT_LT(r, 1e-9);
}

// Axial chain of a 10 m collar in 2 segments with a 400 kg item at s = 2.5 m (in the lower segment),
// top on a zero-flow source (spring-type end), bottom free (mass-type): fixed -k- m_1 -k- m_2 with
// k = E A / h, m_1 = rho A h (the upper segment, its top half moved down) + (rho A h + M) / 2 and
// m_2 = (rho A h + M) / 2. The chain's two frequencies solve det(K - w^2 M) = 0 here, and both must be
// frequencies of the model (beside the lateral ones).
TEST(BhaAxialDrag, LumpedItemsAddToTheAxialChainMass) {
  const double L = 10, E = 2e11, rho = 8000, od = 0.2, M = 400;
  auto built = xml::load_string(R"(<model name="m">
  <element id="fix" type="Sf" value="0"/>
  <component id="bha" type="Bha" planes="1" modes="1" element_length="0.5" include_weight="0" axial_segments="2">
    <section length="2.5" outer_diameter="0.2" youngs_modulus="2e11" density="8000"/>
    <mass name="tool" mass="400"/>
    <section length="7.5" outer_diameter="0.2" youngs_modulus="2e11" density="8000"/>
  </component>
  <connect from="fix" to="bha.top"/>
  <simulation t_end="0.01" dt_out="1e-3"/>
</model>)");
  auto& model = *built.model;
  const double area = kPi * od * od / 4, h = L / 2, k = E * area / h, ms = rho * area * h;
  Eigen::Matrix2d K, Mm;
  K << 2 * k, -k, -k, k;
  Mm << ms + 0.5 * (ms + M), 0, 0, 0.5 * (ms + M);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(K, Mm);
  // Linearised at rest by central differences (the coupling is quadratic in the lateral state).
  const std::size_t n = model.state_size(), np = model.physical_state_count();
  Eigen::MatrixXd J(np, np);
  std::vector<double> x(n, 0.0), up(n), down(n);
  for (std::size_t c = 0; c < np; ++c) {
    x[c] = 1e-6;
    model.derivatives(0.0, x.data(), up.data());
    x[c] = -1e-6;
    model.derivatives(0.0, x.data(), down.data());
    x[c] = 0.0;
    for (std::size_t r = 0; r < np; ++r)
      J(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = (up[r] - down[r]) / 2e-6;
  }
  // J mixes spring stiffnesses (1.3e9 N/m) with inverse masses (5e-4 1/kg): Eigen's EigenSolver does not
  // balance, and on the raw J its eigenvalues were 1.5e-5 (mode 1) and 3.4e-6 (mode 2) low, the
  // "5e-6 offset" once blamed on the model. Balanced first (a diagonal similarity equalising row and
  // column norms: Parlett & Reinsch, "Balancing a matrix for calculation of eigenvalues and
  // eigenvectors", Numer. Math. 13, 1969; LAPACK's dgebal), the chain's frequencies are exact.
  for (int sweep = 0; sweep < 50; ++sweep)
    for (Eigen::Index i = 0; i < J.rows(); ++i) {
      double column = 0, row = 0;
      for (Eigen::Index j = 0; j < J.rows(); ++j)
        if (j != i) column += std::fabs(J(j, i)), row += std::fabs(J(i, j));
      if (column > 0 && row > 0) {
        const double f = std::sqrt(row / column);
        J.col(i) *= f;
        J.row(i) /= f;
      }
    }
  const Eigen::VectorXcd ev = J.eigenvalues();
  for (Eigen::Index i = 0; i < 2; ++i) {
    const double w = std::sqrt(es.eigenvalues()[i]);
    double nearest = 1e300;
    for (Eigen::Index j = 0; j < ev.size(); ++j) nearest = std::min(nearest, std::fabs(std::fabs(ev[j].imag()) - w));
    // Leaving the item out moves mode 1 by 8 %, a 0.5 % error in its mass by 1.3e-4; measured: 4e-16.
    EXPECT_LT(nearest, 1e-12 * w) << "axial mode " << i + 1 << " at " << w << " rad/s";
  }
}

// Viscous drag c_v per length on a uniform pinned-pinned Bha: every mode decays at sigma = c_v / (2 mu),
// so w(L/2, t) = A0 e^{-sigma t} (cos w_d t + sigma / w_d sin w_d t), w_d = sqrt(w^2 - sigma^2), with
// w = (pi / L)^2 sqrt(EI / mu) and mu the steel + annular added + bore mud mass per length.
TEST(BhaAxialDrag, ViscousMudDragDecaysAModeAsTheDampedOscillator) {
  const double L = 20, Do = 0.2032, Di = 0.0714, E = 210e9, rho = 7850, rho_m = 1200, cv = 40, A0 = 0.01;
  auto built = xml::load_string(R"(<model name="m">
  <component id="bha" type="Bha" planes="1" modes="1" element_length="0.5" include_weight="0" mud_density="1200"
             mud_viscous_drag="40" initial_amplitude="0.01">
    <section length="20" outer_diameter="0.2032" inner_diameter="0.0714"/>
    <point name="mid" x="10"/>
  </component>
  <probe name="w" component="bha" output="mid.x.displacement"/>
  <simulation t_end="20" dt_out="0.01"/>
</model>)");
  const double mu = rho * kPi / 4 * (Do * Do - Di * Di) + rho_m * kPi / 4 * (Do * Do + Di * Di);
  const double EI = E * kPi / 64 * (std::pow(Do, 4) - std::pow(Di, 4));
  const double w = std::pow(kPi / L, 2) * std::sqrt(EI / mu), sigma = cv / (2 * mu);
  const double wd = std::sqrt(w * w - sigma * sigma);
  const auto h = run_probes(*built.model, 20.0, 0.01);
  ASSERT_GT(sigma * 20.0, 1.0);  // decays by more than e over the run
  double worst = 0;
  for (std::size_t i = 0; i < h[0].size(); ++i) {
    const double t = 0.01 * static_cast<double>(i);
    worst = std::max(
        worst, std::fabs(h[0][i] - A0 * std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t))));
  }
  EXPECT_LT(worst, 1e-4 * A0);
}

// Wall friction of a contact stabilizer (friction = mu, rotary speed Omega counter-clockwise): a
// constant force F0 along +x at the stabilizer pushes it onto the wall. The blade surface slides on
// the wall at r_b Omega along t = (-y, x)/r, so the wall's friction on the string is -mu N t and the
// string settles off the x axis, toward -y. At rest the beam's elastic force at the point is parallel
// to its deflection (both planes have the same flexibility), so the load on the point has no
// tangential part: -F0 sin(theta) - mu N = 0, theta the deflection's angle from +x and N the normal
// wall force (a rolling-without-whirl statics balance; e.g. Jansen, "Nonlinear rotor dynamics as
// applied to oilwell drillstring vibrations", J. Sound Vib. 147 (1991), for the friction direction).
TEST(BhaAxialDrag, BladeFrictionTurnsTheStaticContactAgainstTheRotation) {
  const double F0 = 5000, mu = 0.3;
  auto built = xml::load_string(R"(<model name="m">
  <element id="push" type="Se" value="5000"/>
  <component id="bha" type="Bha" planes="2" modes="6" element_length="0.5" include_weight="0" hole_diameter="0.3"
             damping_ratio="0.3" contact_stiffness="1e7" rpm="100">
    <section length="10" outer_diameter="0.2032" inner_diameter="0.0714"/>
    <stabilizer name="stab" blade_diameter="0.28" pinned="false" friction="0.3"/>
    <section length="10" outer_diameter="0.2032" inner_diameter="0.0714"/>
    <point name="load" x="10"/>
  </component>
  <connect from="push" to="bha.load.x"/>
  <probe name="x" component="bha" output="stab.x.displacement"/>
  <probe name="y" component="bha" output="stab.y.displacement"/>
  <probe name="N" component="bha" output="stab.side_force"/>
  <probe name="Ft" component="bha" output="stab.friction_force"/>
  <probe name="vx" component="bha" output="stab.x.velocity"/>
  <probe name="vy" component="bha" output="stab.y.velocity"/>
  <simulation t_end="10" dt_out="0.01"/>
</model>)");
  const auto h = run_probes(*built.model, 10.0, 0.01);
  const double x = h[0].back(), y = h[1].back(), N = h[2].back(), Ft = h[3].back();
  EXPECT_LT(std::hypot(h[4].back(), h[5].back()), 1e-6);  // settled
  ASSERT_GT(N, 0.1 * F0);                                 // on the wall (clearance 10 mm)
  EXPECT_NEAR(std::hypot(x, y), 0.01 + N / 1e7, 1e-9);    // linear contact: r = c + N / K
  EXPECT_LT(y, 0.0);
  EXPECT_NEAR(std::sin(std::atan2(y, x)), -mu * N / F0, 1e-4);
  EXPECT_NEAR(Ft, -mu * N, 1e-6 * N);  // sliding forward: full Coulomb force against the rotation
}

// A contact stabilizer's wall starts at the displacement the initial modal state gives its point: mode 1
// of a pinned-pinned 20 m collar is 1 at mid-span, so initial_amplitude = 12 mm puts the stabilizer there
// 2 mm into its 10 mm clearance: F = K (r - c) = 1e8 x 2e-3 at t = 0 (it started at 0 before).
TEST(BhaAxialDrag, ContactStabilizerStartsWhereTheModesPutIt) {
  for (const char* planes : {"1", "2"}) {
    auto built = xml::load_string(std::string(R"(<model name="m">
  <component id="bha" type="Bha" planes=")") +
                                  planes +
                                  R"(" modes="2" element_length="0.5" include_weight="0" hole_diameter="0.3"
             contact_stiffness="1e8" initial_amplitude="0.012">
    <section length="10" outer_diameter="0.2032" inner_diameter="0.0714"/>
    <stabilizer name="stab" blade_diameter="0.28" pinned="false"/>
    <section length="10" outer_diameter="0.2032" inner_diameter="0.0714"/>
  </component>
  <probe name="x" component="bha" output="stab.x.displacement"/>
  <probe name="N" component="bha" output="stab.side_force"/>
  <simulation t_end="0.01" dt_out="1e-3"/>
</model>)");
    auto& m = *built.model;
    std::vector<double> x(m.state_size()), y(m.probe_count());
    m.initial_state(x.data());
    m.sample_outputs(0.0, x.data(), y.data());
    EXPECT_NEAR(y[0], 0.012, 1e-12) << planes;
    EXPECT_NEAR(y[1], 1e8 * 0.002, 1e-3) << planes;
  }
}

TEST(BhaAxialDrag, FrictionNeedsAContactStabilizerInTwoPlanes) {
  EXPECT_THROW(xml::load_string(R"(<model name="m">
  <component id="bha" type="Bha" modes="1" hole_diameter="0.3">
    <section length="10" outer_diameter="0.2"/>
    <stabilizer name="stab" friction="0.3"/>
    <section length="10" outer_diameter="0.2"/>
  </component>
  <simulation t_end="0.01" dt_out="1e-3"/>
</model>)"),
               ModelError);
}

TEST(BhaAxialDrag, PointsNamedLikeTheAxialPortsAreRefused) {
  EXPECT_THROW(xml::load_string(R"(<model name="m">
  <component id="bha" type="Bha" modes="1" axial_segments="2">
    <section length="10" outer_diameter="0.2"/>
    <point name="top" x="5"/>
  </component>
  <simulation t_end="0.01" dt_out="1e-3"/>
</model>)"),
               ModelError);
}

}  // namespace
}  // namespace drillbond
