// MultiSpanBha: FE modes exposed as a modal bond graph. Checks against closed forms (one pinned-pinned
// span, Blevins table 8-1; Euler factor 1 - P/P_n), against a direct fe::solve_beam of the same BHA,
// and the compiled model's own eigenvalues (both planes). RK4 below is local, independent of sim/.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "components/beam_fe.h"
#include "components/component.h"
#include "components/multi_span_bha.h"
#include "graph/compiled_model.h"
#include "lateral_assembly.h"

namespace drillbond {
namespace {

using namespace drillbond::lateral_testing;

constexpr double pi = std::numbers::pi;
const double kE = 210e9, kRho = 7850.0, kDo = 0.2032, kDi = 0.0714;
const double kA = pi * (kDo * kDo - kDi * kDi) / 4.0, kI = pi * (std::pow(kDo, 4) - std::pow(kDi, 4)) / 64.0;
const double kEI = kE * kI, kMu = kRho * kA;

std::map<std::string, double> one_span(double L, double wob, int modes) {
  return {{"section1_length", L}, {"section1_outer_diameter", kDo}, {"section1_inner_diameter", kDi},
          {"wob", wob},           {"include_weight", 0.0},         {"modes", modes * 1.0},
          {"elements_per_span", 40.0}};
}

std::vector<double> eigen_frequencies(CompiledModel& m) {
  const std::size_t n = m.physical_state_count(), N = m.state_size();
  std::vector<double> J(N * N);
  EXPECT_TRUE(m.analytic_jacobian(0.0, std::vector<double>(N, 0.0).data(), J.data()));
  Eigen::MatrixXd A(n, n);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) A(r, c) = J[r * N + c];
  const Eigen::VectorXcd ev = A.eigenvalues();
  std::vector<double> w;
  for (Eigen::Index i = 0; i < ev.size(); ++i)
    if (ev[i].imag() > 1e-9 * ev.cwiseAbs().maxCoeff()) w.push_back(ev[i].imag());
  std::sort(w.begin(), w.end());
  return w;
}

// The same from a central-difference Jacobian (fields and state-modulated sources have no analytic one;
// the model is linear, so the differences are exact to rounding).
std::vector<double> eigen_frequencies_fd(CompiledModel& m) {
  const std::size_t n = m.physical_state_count(), N = m.state_size();
  std::vector<double> x(N, 0.0), fp(N), fm(N);
  Eigen::MatrixXd A(n, n);
  for (std::size_t c = 0; c < n; ++c) {
    const double h = 1e-3;
    x[c] = h;
    m.derivatives(0.0, x.data(), fp.data());
    x[c] = -h;
    m.derivatives(0.0, x.data(), fm.data());
    x[c] = 0;
    for (std::size_t r = 0; r < n; ++r) A(r, c) = (fp[r] - fm[r]) / (2 * h);
  }
  const Eigen::VectorXcd ev = A.eigenvalues();
  std::vector<double> w;
  for (Eigen::Index i = 0; i < ev.size(); ++i)
    if (ev[i].imag() > 1e-9 * ev.cwiseAbs().maxCoeff()) w.push_back(ev[i].imag());
  std::sort(w.begin(), w.end());
  return w;
}

struct Registered {
  Registered() { dc::register_multi_span_bha(); }
} registered;

TEST(MultiSpanBha, SingleSpanMatchesClosedFormInBothPlanes) {
  const double L = 26.0, Pcr = pi * pi * kEI / (L * L);
  for (double P : {0.0, 150e3}) {
    Assembly a;
    a.add("MultiSpanBha", "bha", one_span(L, P, 4), {{"mid", 10.4, {}}});
    auto& bha = a.get<dc::MultiSpanBha>("bha");
    for (std::size_t n = 1; n <= 4; ++n) {
      const double w = std::pow(n * pi / L, 2) * std::sqrt(kEI / kMu) * std::sqrt(1 - P / (n * n * Pcr));
      EXPECT_NEAR(bha.frequency(n), w / (2 * pi), 2e-5 * w) << "P " << P << " mode " << n;
      EXPECT_NEAR(bha.shape(n, 10.4), std::sin(n * pi * 10.4 / L) * (n == 1 ? 1.0 : std::copysign(1.0, bha.shape(n, 10.4) * std::sin(n * pi * 10.4 / L))), 1e-4);
    }
    a.connect("bha.mid.x", "ground");  // (no connection needed for eigenvalues; use_port only)
    a.conns.clear();
    auto m = a.compile();
    ASSERT_TRUE(m->is_linear());
    const auto w = eigen_frequencies(*m);
    ASSERT_EQ(w.size(), 8u);  // 4 modes x 2 planes
    for (std::size_t n = 1; n <= 4; ++n) {
      EXPECT_NEAR(w[2 * n - 2] / (2 * pi), bha.frequency(n), 1e-9 * bha.frequency(n));
      EXPECT_NEAR(w[2 * n - 1] / (2 * pi), bha.frequency(n), 1e-9 * bha.frequency(n));
    }
  }
}

TEST(MultiSpanBha, ThreeSpansAgreeWithDirectFeAndPinStabilizers) {
  // 8 in collars, 12-1/4 in hole; stabilizers at 1, 10 and 28 m; 36 m of collars; WOB 100 kN.
  Assembly a;
  std::map<std::string, double> p = {{"section1_length", 36.0},  {"section1_outer_diameter", kDo},
                                     {"section1_inner_diameter", kDi}, {"stabilizer1_position", 1.0},
                                     {"stabilizer2_position", 10.0}, {"stabilizer3_position", 28.0},
                                     {"wob", 100e3},               {"mud_density", 1200.0},
                                     {"modes", 6.0},               {"top_condition", 2.0}};
  a.add("MultiSpanBha", "bha", p, {{"s1", 5.5, {}}, {"s2", 19.0, {}}, {"stab", 10.0, {}}});
  auto& bha = a.get<dc::MultiSpanBha>("bha");
  namespace fe = drillbond::components::fe;
  fe::BeamModel model;
  model.sections = {fe::tube_section(36.0, kE, kRho, kDo, kDi, 1200.0, 1.0)};
  model.pinned_at = {1.0, 10.0, 28.0};
  model.top = fe::EndCondition::Free;
  model.elements_per_span = 20;
  const fe::AxialForceProfile prof(100e3, kRho, 1200.0, model.sections);
  model.axial_force = [prof](double s) { return prof.effective(s); };
  const auto ref = fe::solve_beam(model, 6);
  for (std::size_t n = 1; n <= 6; ++n) EXPECT_NEAR(bha.frequency(n), ref.frequency_hz(n - 1), 1e-12 * std::fabs(ref.frequency_hz(n - 1)));
  EXPECT_EQ(bha.shape(1, 10.0), 0.0);
  EXPECT_NEAR(bha.axial_force(0.0), -100e3, 1e-6);
  EXPECT_NEAR(bha.axial_force(36.0), -100e3 + (kRho - 1200.0) * 9.80665 * kA * 36.0, 1e-6);
  EXPECT_NEAR(bha.participation(), ref.participation_sum(6), 1e-12);
  const auto notes = bha.notes();
  ASSERT_FALSE(notes.empty());
  EXPECT_TRUE(contains(notes[0], "f1 = ")) << notes[0];
  for (const auto& n : notes) std::printf("note: %s\n", n.c_str());
  for (std::size_t n = 1; n <= 6; ++n)
    std::printf("three-span f%zu = %.5f Hz, participation so far %.4f\n", n, bha.frequency(n), ref.participation_sum(n));
  a.probe("part", "bha", "participation");
  a.probe("f1", "bha", "frequency1");
  auto m = a.compile();
  std::vector<double> x(m->state_size(), 0.0), out(2);
  m->sample_outputs(0, x.data(), out.data());
  EXPECT_NEAR(out[0], bha.participation(), 1e-15);
  EXPECT_NEAR(out[1], bha.frequency(1), 1e-15);
}

TEST(MultiSpanBha, LowParticipationWarnsAndBadInputFails) {
  Assembly a;
  a.add("MultiSpanBha", "bha", one_span(26.0, 0.0, 1));
  const auto notes = a.get<dc::MultiSpanBha>("bha").notes();
  bool warned = false;
  for (const auto& n : notes) warned |= contains(n, "< 90 %");
  EXPECT_TRUE(warned);  // one mode: 8/pi^2 = 81 %
  EXPECT_NEAR(a.get<dc::MultiSpanBha>("bha").participation(), 8 / (pi * pi), 1e-4);
  Assembly b;
  auto p = one_span(26.0, 0.0, 2);
  p["stabilizer1_position"] = 30.0;
  EXPECT_TRUE(contains(error_of([&] { b.add("MultiSpanBha", "bha", p); }), "stabilizer1_position")) ;
  p = one_span(26.0, 0.0, 2);
  p["section3_length"] = 5.0;
  p["section3_outer_diameter"] = 0.2;
  EXPECT_TRUE(contains(error_of([&] { b.add("MultiSpanBha", "bha", p); }), "without gaps"));
}

TEST(MultiSpanBha, FreeVibrationAndOutputs) {
  // Initial mode-1 amplitude 5 mm in x: displacement at a point follows phi_1(s) eta cos(w1 t); y stays 0.
  Assembly a;
  auto p = one_span(20.0, 0.0, 3);
  p["initial_amplitude"] = 0.005;
  a.add("MultiSpanBha", "bha", p, {{"q", 5.0, {}}});
  auto& bha = a.get<dc::MultiSpanBha>("bha");
  a.probe("x", "bha", "q.x.displacement");
  a.probe("y", "bha", "q.y.displacement");
  a.probe("r", "bha", "q.radial");
  a.probe("vx", "bha", "q.x.velocity");
  auto m = a.compile();
  const double w1 = 2 * pi * bha.frequency(1), T = 2 * pi / w1;
  double max_err = 0, max_y = 0;
  run_rk4(*m, T, 4000, 10, [&](double t, const double* x) {
    const auto o = outputs_at(*m, t, x);
    const double exact = bha.shape(1, 5.0) * 0.005 * std::cos(w1 * t);
    max_err = std::max(max_err, std::fabs(o[0] - exact));
    max_y = std::max(max_y, std::fabs(o[1]));
    EXPECT_NEAR(o[2], std::fabs(o[0]), 1e-15);
  });
  EXPECT_LT(max_err, 1e-9);
  EXPECT_EQ(max_y, 0.0);
  EXPECT_NEAR(bha.shape(1, 5.0), std::sin(pi / 4), 1e-4);
}


// Torque coupling: the compiled modal bond graph (8 FE modes per plane, C-field + end-slope sources)
// against the full two-plane FE eigenproblem (fe::coupled_frequencies_hz, no truncation), and the
// energy audit: the conservative part is stored in the C-field, the end part's work is supplied.
TEST(MultiSpanBha, TorqueCouplesPlanesAndKeepsEnergyBalance) {
  const double L = 20.0, Tcr = 2 * pi * kEI / L;
  for (double frac : {0.3, 0.7}) {
    Assembly a;
    auto p = one_span(L, 0.0, 8);
    p["torque"] = frac * Tcr;
    p["initial_amplitude"] = 0.01;
    a.add("MultiSpanBha", "bha", p, {{"q", 7.0, {}}});
    auto& bha = a.get<dc::MultiSpanBha>("bha");
    ASSERT_TRUE(bha.torque_coupled());
    EXPECT_GT(bha.torque_end().cwiseAbs().maxCoeff(), 0.0);  // pinned ends: the end slopes are free
    a.probe("x", "bha", "q.x.displacement");
    a.probe("y", "bha", "q.y.displacement");
    auto m = a.compile();
    const auto w = eigen_frequencies_fd(*m);
    const auto full = dc::fe::coupled_frequencies_hz(bha.beam(), frac * Tcr);
    ASSERT_EQ(w.size(), 16u);
    for (std::size_t k = 0; k < 6; ++k) {
      std::printf("T/Tcr %.1f k %zu bond graph %.6f Hz full FE %.6f Hz uncoupled %.6f\n", frac, k, w[k] / (2 * pi), full[k],
                  bha.frequency(k / 2 + 1));
      EXPECT_NEAR(w[k] / (2 * pi), full[k], 2e-3 * full[k]) << frac << " " << k;
    }
    EXPECT_LT(w[0] / (2 * pi), bha.frequency(1));  // torque lowers the frequency
    // Free vibration: the x deflection feeds y through the torque; the audit balances.
    double max_y = 0;
    const double T1 = 1.0 / bha.frequency(1);
    const auto x = run_rk4(*m, 2 * T1, 20000, 50, [&](double t, const double* s) {
      max_y = std::max(max_y, std::fabs(outputs_at(*m, t, s)[1]));
    });
    EXPECT_GT(max_y, 1e-4);
    const auto audit = m->energy_audit(2 * T1, x.data());
    std::printf("  stored %.6g supplied %.6g residual %.3g\n", audit.stored, audit.supplied, audit.residual);
    EXPECT_GT(std::fabs(audit.supplied), 1e-6 * audit.stored);  // the end part does work
    EXPECT_LT(std::fabs(audit.residual), 1e-7 * audit.stored);
  }
  Assembly b;
  auto p = one_span(L, 0.0, 2);
  p["torque"] = 1e4;
  p["planes"] = 1;
  EXPECT_TRUE(contains(error_of([&] { b.add("MultiSpanBha", "bha", p); }), "planes = 2"));
}

}  // namespace
}  // namespace drillbond
