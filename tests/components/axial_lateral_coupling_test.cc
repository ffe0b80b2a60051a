// Axial-lateral coupling of ModalBeamSpan (axial_segments > 0) against references written here:
// - the chord shortening 1/2 int w'^2 dx of the closed-form static deflection of a simply supported
//   beam under a point load (Roark's "Formulas for Stress and Strain", table 8.1 case 1e);
// - the principal parametric resonance region of a pinned column under P0 + P1 cos(W t) (Bolotin,
//   "The Dynamic Stability of Elastic Systems", ch. 1): the single-mode Mathieu equation
//   m eta'' + (k0 - P(t) g) eta = 0, g = (pi/L)^2 L/2, whose Floquet multipliers come from a monodromy
//   matrix integrated in the test;
// - the large-amplitude frequency of a pinned beam with axially immovable ends (Woinowsky-Krieger,
//   J. Appl. Mech. 17 (1950) 35-36): m eta'' + k0 eta + alpha eta^3 = 0, alpha = E A pi^4 / (8 L^3), whose
//   exact period is the quadrature T = 4 int_0^(pi/2) dtheta / sqrt(w0^2 + alpha A^2 (1 + sin^2 theta) / (2 m));
// - the energy audit on coupled free vibration.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "compiler/compiled_model.h"
#include "components/component.h"
#include "components/modal_beam_span.h"
#include "sim/integrator.h"

namespace drillbond {
namespace {

namespace dc = drillbond::components;
constexpr double pi = std::numbers::pi;

// A 7 in x 2 13/16 in steel collar, 20 m between pinned ends.
const double kL = 20.0, kE = 207e9, kRho = 7850.0, kDo = 0.1778, kDi = 0.0714;
const double kA = pi * (kDo * kDo - kDi * kDi) / 4.0;
const double kI = pi * (std::pow(kDo, 4) - std::pow(kDi, 4)) / 64.0;
const double kEI = kE * kI;
const double kPcr = pi * pi * kEI / (kL * kL);
// Galerkin single-mode coefficients of phi = sin(pi x / L): modal mass, unloaded stiffness, geometric factor.
const double kM1 = kRho * kA * kL / 2.0;
const double kK1 = kL / 2.0 * kEI * std::pow(pi / kL, 4);
const double kG1 = kL / 2.0 * std::pow(pi / kL, 2);

struct Model {
  BondGraph g;
  std::unique_ptr<dc::Component> span;
  dc::Wiring wiring;
  std::vector<std::pair<dc::Wiring::End, dc::Wiring::End>> links;  // source element, span port

  Model(std::map<std::string, double> params, std::vector<dc::PointSpec> points = {},
        const std::string& type = "ModalBeamSpan") {
    std::map<std::string, dc::RawParameter> raw;
    for (const auto& [k, v] : params) raw[k] = dc::RawParameter{v, {}};
    span = dc::create_component(type, "span", {}, raw, std::move(points));
  }
  void source(const std::string& id, ElementKind kind, LawPtr law, const std::string& port) {
    Element e;
    e.id = id;
    e.kind = kind;
    e.law = std::move(law);
    if (kind == ElementKind::C) e.initial_state = {0.0};
    g.add_element(std::move(e));
    links.emplace_back(dc::Wiring::plain(id), wiring.attach(*span, port));
    wiring.connect(links.back().first, links.back().second);
  }
  std::unique_ptr<CompiledModel> compile(const std::vector<std::string>& outputs) {
    wiring.resolve(g);
    wiring.build(*span, g);
    for (const auto& [a, b] : links) g.add_bond(a.element, b.element);
    std::vector<ProbeSpec> probes;
    for (const auto& o : outputs) {
      ProbeSpec p;
      p.name = o;
      p.quantity = ProbeQuantity::Custom;
      p.custom = span->output(o);
      probes.push_back(std::move(p));
    }
    return CompiledModel::compile(std::move(g), std::move(probes));
  }
};

std::map<std::string, double> collar(double P, int modes, int segments) {
  return {{"length", kL},          {"youngs_modulus", kE}, {"density", kRho},      {"outer_diameter", kDo},
          {"inner_diameter", kDi}, {"axial_load", P},      {"modes", modes * 1.0}, {"axial_segments", segments * 1.0}};
}

LawPtr constant(double v) { return std::make_shared<ConstantLaw>(v); }

// Runs the model with dopri5 at tight tolerance; cb(t, x, outputs) at every dt.
template <class F>
void run(CompiledModel& m, double t_end, double dt, F&& cb, double accuracy = 1e-10) {
  IntegratorSettings s;
  s.method = "dopri5";
  s.accuracy = accuracy;
  s.t_end = t_end;
  s.dt_out = dt;
  std::vector<double> y(m.probe_count());
  const auto out = integrate(m, s, [&](double t, const double* x) {
    m.sample_outputs(t, x, y.data());
    cb(t, x, y);
    return true;
  });
  ASSERT_EQ(out.reason, StopReason::Completed) << out.message;
}

TEST(AxialLateralCoupling, StaticLateralLoadShortensTheChordByHalfTheIntegralOfTheSlopeSquared) {
  // Top axially fixed (spring-type end on a zero flow source), bottom free; a constant lateral force F
  // at x = a. Damped to rest, the bottom rises by 1/2 int w'^2 dx of the static deflection.
  const double F = 1200.0, a = 7.0, b = kL - a;
  auto p = collar(0.0, 8, 4);
  p["damping_ratio"] = 1.0;
  p["axial_damping_per_length"] = 2.0 * kRho * kA * 400.0;  // ~critical for the first axial mode (~400 rad/s)
  p["top_end"] = 1.0;
  Model model(p, {{"load", a, {}}});
  model.source("fix", ElementKind::Sf, constant(0.0), "top");
  model.source("push", ElementKind::Se, constant(F), "load");
  // A zero-force C on the free bottom end integrates its velocity: a displacement sensor of our own.
  model.source("sensor", ElementKind::C, std::make_shared<LinearLaw>(0.0), "bottom");
  auto m = model.compile({"bottom.displacement", "shortening", "load.displacement"});
  std::vector<double> last;
  double sensor = 0;
  const std::size_t sensor_state = ModelLayout(*m).state_index("sensor");
  run(*m, 4.0, 0.5, [&](double, const double* x, const std::vector<double>& y) {
    last = y;
    sensor = x[sensor_state];
  });

  // Roark: w'(x) = F b (L^2 - b^2 - 3 x^2) / (6 L EI) for x <= a, -F a (L^2 - a^2 - 3 (L - x)^2) / (6 L EI) beyond.
  const auto slope = [&](double x) {
    return x <= a ? F * b * (kL * kL - b * b - 3 * x * x) / (6 * kL * kEI)
                  : -F * a * (kL * kL - a * a - 3 * (kL - x) * (kL - x)) / (6 * kL * kEI);
  };
  const auto simpson = [&](double lo, double hi) {
    const int n = 2000;
    const double h = (hi - lo) / n;
    double s = 0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2), d = slope(lo + i * h);
      s += w * d * d;
    }
    return s * h / 3;
  };
  const double shortening = 0.5 * (simpson(0, a) + simpson(a, kL));
  const double w_a = F * a * a * b * b / (3 * kEI * kL);  // deflection under the load
  EXPECT_NEAR(last[2], w_a, 1e-3 * w_a);                  // at rest (modal truncation: 8 modes)
  EXPECT_NEAR(last[1], shortening, 1e-3 * shortening);
  const double u_bottom = -sensor;  // the bond points out of the sensor C: its state integrates -v_bottom
  EXPECT_NEAR(-u_bottom, shortening, 1e-3 * shortening);  // the free end moves up by the shortening
  EXPECT_NEAR(last[0], u_bottom, 1e-6 * shortening);      // and the span's own output says so
}

// |trace| of the monodromy matrix of m eta'' + (k0 - (P0 + P1 cos W t) g) eta = 0 over one period.
double monodromy_trace(double P0, double P1, double W) {
  const double T = 2 * pi / W;
  const int steps = 4000;
  const double h = T / steps;
  double tr = 0;
  for (int col = 0; col < 2; ++col) {
    double x[2] = {col == 0 ? 1.0 : 0.0, col == 1 ? 1.0 : 0.0};
    const auto f = [&](double t, const double* s, double* d) {
      d[0] = s[1];
      d[1] = -(kK1 - (P0 + P1 * std::cos(W * t)) * kG1) / kM1 * s[0];
    };
    for (int i = 0; i < steps; ++i) {
      const double t = i * h;
      double k1[2], k2[2], k3[2], k4[2], tmp[2];
      f(t, x, k1);
      for (int j = 0; j < 2; ++j) tmp[j] = x[j] + 0.5 * h * k1[j];
      f(t + 0.5 * h, tmp, k2);
      for (int j = 0; j < 2; ++j) tmp[j] = x[j] + 0.5 * h * k2[j];
      f(t + 0.5 * h, tmp, k3);
      for (int j = 0; j < 2; ++j) tmp[j] = x[j] + h * k3[j];
      f(t + h, tmp, k4);
      for (int j = 0; j < 2; ++j) x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    tr += x[col];
  }
  return std::fabs(tr);
}

// Largest |eta| over a run of the full model (span with 2 axial segments) driven through its top port.
double parametric_response(double P0, double P1, double W, double t_end, double eta0) {
  auto p = collar(P0, 1, 2);
  p["bottom_end"] = 1.0;
  p["initial_amplitude"] = eta0;
  Model model(p);
  model.source("load", ElementKind::Se,
               std::make_shared<ExpressionLaw>(dc::format_number(P0, 17) + " + " + dc::format_number(P1, 17) +
                                                   " * cos(" + dc::format_number(W, 17) + " * t)",
                                               std::vector<std::string>{}, std::map<std::string, double>{}),
               "top");
  model.source("fix", ElementKind::Sf, constant(0.0), "bottom");
  auto m = model.compile({"mode1.displacement"});
  double peak = 0;
  run(
      *m, t_end, 0.01,
      [&](double, const double*, const std::vector<double>& y) { peak = std::max(peak, std::fabs(y[0])); }, 1e-9);
  return peak;
}

TEST(AxialLateralCoupling, PrincipalParametricResonanceRegionMatchesFloquet) {
  const double P0 = 0.3 * kPcr, P1 = 0.2 * kPcr;
  const double w = std::sqrt((kK1 - P0 * kG1) / kM1);  // loaded mode-1 frequency
  // Region boundaries: |trace| = 2, bracketed between the centre 2w (inside) and 2w (1 -+ 0.25) (outside).
  const auto boundary = [&](double outside) {
    double in = 2 * w, out = outside;
    EXPECT_GT(monodromy_trace(P0, P1, in), 2.0);
    EXPECT_LT(monodromy_trace(P0, P1, out), 2.0);
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (in + out);
      (monodromy_trace(P0, P1, mid) > 2.0 ? in : out) = mid;
    }
    return 0.5 * (in + out);
  };
  const double lo = boundary(2 * w * 0.75), hi = boundary(2 * w * 1.25);
  ASSERT_GT(hi - lo, 0.1 * w);  // a region wide enough that 1 % margins are meaningful
  const double eta0 = 1e-6, t_end = 60.0;
  const double inside_lo = parametric_response(P0, P1, 1.01 * lo, t_end, eta0);
  const double inside_hi = parametric_response(P0, P1, 0.99 * hi, t_end, eta0);
  const double outside_lo = parametric_response(P0, P1, 0.99 * lo, t_end, eta0);
  const double outside_hi = parametric_response(P0, P1, 1.01 * hi, t_end, eta0);
  EXPECT_GT(inside_lo, 1e3 * eta0) << "lower boundary " << lo;
  EXPECT_GT(inside_hi, 1e3 * eta0) << "upper boundary " << hi;
  EXPECT_LT(outside_lo, 30 * eta0) << "lower boundary " << lo;
  EXPECT_LT(outside_hi, 30 * eta0) << "upper boundary " << hi;
}

// The same collar as a one-section MultiSpanBha (FE modes, pinned ends, constant load, one plane).
std::map<std::string, double> bha(double wob, int modes, int segments) {
  return {{"section1_length", kL},
          {"section1_outer_diameter", kDo},
          {"section1_inner_diameter", kDi},
          {"youngs_modulus", kE},
          {"density", kRho},
          {"wob", wob},
          {"include_weight", 0.0},
          {"elements_per_span", 24.0},
          {"planes", 1.0},
          {"modes", modes * 1.0},
          {"axial_segments", segments * 1.0}};
}

class ImmovableEnds : public ::testing::TestWithParam<std::string> {};

TEST_P(ImmovableEnds, StiffenModeOneAsTheDuffingQuadrature) {
  // Both ends axially fixed: the deflection stretches the span, N = -E A s / L (tension), and mode 1 obeys
  // m eta'' + k0 eta + alpha eta^3 = 0 with alpha = E A pi^4 / (8 L^3). Amplitude ~ a hole clearance.
  const double A = 0.05;
  const bool fe = GetParam() == "MultiSpanBha";
  auto p = fe ? bha(0.0, 1, 3) : collar(0.0, 1, 3);
  p["top_end"] = p["bottom_end"] = 1.0;
  p["initial_amplitude"] = A;
  Model model(p, {}, GetParam());
  model.source("fix_top", ElementKind::Sf, constant(0.0), "top");
  model.source("fix_bottom", ElementKind::Sf, constant(0.0), "bottom");
  auto m = model.compile({fe ? "mode1.x.displacement" : "mode1.displacement"});
  std::vector<double> crossings;  // downward zero crossings
  double t_prev = 0, y_prev = A;
  run(*m, 10.0, 1e-3, [&](double t, const double*, const std::vector<double>& y) {
    if (y_prev > 0 && y[0] <= 0) crossings.push_back(t_prev + (t - t_prev) * y_prev / (y_prev - y[0]));
    t_prev = t;
    y_prev = y[0];
  });
  ASSERT_GE(crossings.size(), 5u);
  const double T_sim = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);

  const double alpha = kE * kA * std::pow(pi, 4) / (8 * std::pow(kL, 3));
  const double w0sq = kK1 / kM1;
  const int n = 4000;
  double T = 0;
  for (int i = 0; i <= n; ++i) {  // Simpson on the smooth integrand
    const double th = 0.5 * pi * i / n, s = std::sin(th);
    const double f = 1 / std::sqrt(w0sq + alpha * A * A * (1 + s * s) / (2 * kM1));
    T += ((i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2)) * f;
  }
  T *= 4 * (0.5 * pi / n) / 3;
  const double T_linear = 2 * pi / std::sqrt(w0sq);
  EXPECT_LT(T, 0.95 * T_linear);  // the rise is well above the tolerance
  EXPECT_NEAR(T_sim, T, 0.01 * T);
}

INSTANTIATE_TEST_SUITE_P(AxialLateralCoupling, ImmovableEnds, ::testing::Values("ModalBeamSpan", "MultiSpanBha"));

TEST(AxialLateralCoupling, MultiSpanBhaPrestressGivesTheBeamColumnFrequencies) {
  // Top pushed down with the WOB, bottom axially fixed: at rest, the linearised lateral frequencies are
  // the pinned beam-column's w_n^2 = (n pi / L)^4 EI / mu (1 - P / P_n), P_n = n^2 P_cr (Timoshenko & Gere 1.8).
  const double P = 0.4 * kPcr;
  auto p = bha(P, 3, 4);
  p["bottom_end"] = 1.0;
  Model model(p, {}, "MultiSpanBha");
  model.source("wob", ElementKind::Se, constant(P), "top");
  model.source("fix", ElementKind::Sf, constant(0.0), "bottom");
  auto m = model.compile({});
  const std::size_t n = m->physical_state_count(), full = m->state_size();
  std::vector<double> x(full), f0(full), f1(full);
  m->initial_state(x.data());
  m->derivatives(0, x.data(), f0.data());
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(f0[i], 0.0, 1e-9 * P) << m->state_name(i);  // at rest
  Eigen::MatrixXd J(n, n);
  for (std::size_t c = 0; c < n; ++c) {
    const double h = 1e-7 * std::max(1.0, std::fabs(x[c]));
    auto xp = x;
    xp[c] += h;
    m->derivatives(0, xp.data(), f1.data());
    for (std::size_t r = 0; r < n; ++r)
      J(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = (f1[r] - f0[r]) / h;
  }
  std::vector<double> w;
  const Eigen::VectorXcd ev = J.eigenvalues();
  for (Eigen::Index i = 0; i < ev.size(); ++i)
    if (ev[i].imag() > 0) w.push_back(ev[i].imag());
  std::sort(w.begin(), w.end());
  const double mu = kRho * kA;
  for (int k = 1; k <= 3; ++k) {
    const double ref = std::pow(k * pi / kL, 2) * std::sqrt(kEI / mu * (1 - P / (k * k * kPcr)));
    EXPECT_NEAR(w[static_cast<std::size_t>(k - 1)], ref, 1e-3 * ref) << "mode " << k;
  }
}

TEST(AxialLateralCoupling, MultiSpanBhaEnergyAuditWithWeightAndTwoPlanes) {
  // Two sections, a stabilizer, buoyed weight (the prestress varies along the BHA and the interior axial
  // nodes carry their weight): a whirling, axially free-vibrating BHA; the audit counts gravity's work as
  // supplied and closes.
  std::map<std::string, double> p = {{"section1_length", 12.0},
                                     {"section1_outer_diameter", 0.2032},
                                     {"section1_inner_diameter", 0.0714},
                                     {"section2_length", 15.0},
                                     {"section2_outer_diameter", 0.1651},
                                     {"section2_inner_diameter", 0.0714},
                                     {"stabilizer1_position", 12.0},
                                     {"mud_density", 1200.0},
                                     {"wob", 60e3},
                                     {"modes", 3.0},
                                     {"planes", 2.0},
                                     {"elements_per_span", 8.0},
                                     {"initial_amplitude", 0.01},
                                     {"initial_velocity_y", 0.2},
                                     {"axial_segments", 4.0},
                                     {"bottom_end", 1.0}};
  Model model(p, {}, "MultiSpanBha");
  model.source("wob", ElementKind::Se, constant(0.0), "top");  // top end free, nothing holds the string up
  model.source("bit", ElementKind::Sf, constant(0.0), "bottom");
  auto m = model.compile({"shortening"});
  double worst = 0, scale = 0, short_max = 0;
  run(*m, 0.5, 0.01, [&](double t, const double* x, const std::vector<double>& y) {
    const auto au = m->energy_audit(t, x);
    scale = std::max({scale, au.stored, std::fabs(au.supplied)});
    worst = std::max(worst, std::fabs(au.residual));
    short_max = std::max(short_max, y[0]);
  });
  EXPECT_LT(worst, 1e-6 * scale);
  EXPECT_GT(short_max, 0.0);
}

TEST(AxialLateralCoupling, EnergyAuditClosesOnCoupledFreeVibration) {
  // Prestressed span (0.3 P_cr), top axially fixed, bottom free: axial and lateral motion exchange
  // energy through the coupling field only; nothing is supplied or dissipated.
  auto p = collar(0.3 * kPcr, 3, 3);
  p["top_end"] = 1.0;
  p["initial_amplitude"] = 0.03;
  p["initial_velocity_amplitude"] = 0.1;
  Model model(p);
  model.source("fix", ElementKind::Sf, constant(0.0), "top");
  auto m = model.compile({"segment3.force", "shortening"});
  double worst = 0, scale = 0, force_min = 1e300, force_max = -1e300;
  run(*m, 2.0, 0.01, [&](double t, const double* x, const std::vector<double>& y) {
    const auto au = m->energy_audit(t, x);
    scale = std::max(scale, au.stored);
    worst = std::max(worst, std::fabs(au.residual));
    EXPECT_NEAR(au.supplied, 0.0, 1e-9 * au.stored);
    force_min = std::min(force_min, y[0]);
    force_max = std::max(force_max, y[0]);
  });
  EXPECT_LT(worst, 1e-6 * scale);
  EXPECT_GT(force_max - force_min, 0.1 * kPcr);  // the axial DOFs do move
}

// Parts that work about the static state (an unstrained AxialRod above, BitRock's F - wob below) are
// stand-ins here: a spring to ground starting unstrained at each end. Under its static compression
// the coupled BHA must then start at rest (reference: no motion at all). Returns the largest axial
// end velocity and lateral modal momentum over a short run, and the audit's worst residual / scale.
struct RestRun {
  double axial_velocity = 0, lateral_momentum = 0, audit = 0;
  std::vector<double> segment_force;  // at the end of the run
};
RestRun run_between_unstrained_springs(std::map<std::string, double> p, const std::string& type, int segments) {
  Model model(p, {}, type);
  model.source("rod_above", ElementKind::C, std::make_shared<LinearLaw>(1e8), "top");
  model.source("rock_below", ElementKind::C, std::make_shared<LinearLaw>(5e8), "bottom");
  std::vector<std::string> outputs = {"top.velocity", "bottom.velocity"};
  for (int k = 1; k <= segments; ++k) outputs.push_back("segment" + std::to_string(k) + ".force");
  auto m = model.compile(outputs);
  RestRun r;
  double scale = 0;
  run(*m, 0.05, 1e-3, [&](double t, const double* x, const std::vector<double>& y) {
    r.axial_velocity = std::max({r.axial_velocity, std::fabs(y[0]), std::fabs(y[1])});
    for (std::size_t i = 0; i < m->state_size(); ++i)
      if (m->state_name(i).find(".axial.") == std::string::npos && m->state_name(i).find("mass") != std::string::npos)
        r.lateral_momentum = std::max(r.lateral_momentum, std::fabs(x[i]));
    const auto au = m->energy_audit(t, x);
    scale = std::max({scale, std::fabs(au.stored), std::fabs(au.supplied)});
    r.audit = std::max(r.audit, std::fabs(au.residual));
    r.segment_force.assign(y.begin() + 2, y.end());
  });
  r.audit = scale > 0 ? r.audit / scale : r.audit;
  return r;
}

TEST(AxialLateralCoupling, EndPrestressStartsTheSpanAtRestBetweenPartsThatWorkAboutTheStaticState) {
  const double P = 0.3 * kPcr;
  auto p = collar(P, 3, 4);
  p["end_prestress"] = 1.0;
  const RestRun held = run_between_unstrained_springs(p, "ModalBeamSpan", 4);
  EXPECT_LT(held.axial_velocity, 1e-9);
  EXPECT_LT(held.lateral_momentum, 1e-9);
  EXPECT_LT(held.audit, 1e-9);
  for (double f : held.segment_force) EXPECT_NEAR(f, P, 1e-9 * P);  // the total compression stays P
  // Without it the end nodes start with P unbalanced: the release transient the option removes. Its
  // size: node mass m_e = rho A h / 2 on a spring k, so v_max = P / sqrt(k m_e) within a factor ~3.
  p["end_prestress"] = 0.0;
  const RestRun released = run_between_unstrained_springs(p, "ModalBeamSpan", 4);
  const double v_scale = P / std::sqrt(1e8 * kRho * kA * kL / 8);
  EXPECT_GT(released.axial_velocity, 0.3 * v_scale);
  EXPECT_LT(released.audit, 1e-6);
}

TEST(AxialLateralCoupling, EndPrestressHoldsAMultiSpanBhaWithBuoyedWeightAtRest) {
  // Prestress varying with the buoyed weight, two planes, a stabilizer: segment k (from the top, s = L
  // down to 0 in 4 equal parts) carries -N_eff(s_mid) = WOB - w_b s_mid, w_b = (rho - rho_mud) g A.
  const double L = 24.0, Do = 0.2032, Di = 0.0714, wob = 80e3, rho_mud = 1200.0;
  std::map<std::string, double> p = {{"section1_length", L},
                                     {"section1_outer_diameter", Do},
                                     {"section1_inner_diameter", Di},
                                     {"stabilizer1_position", 9.0},
                                     {"mud_density", rho_mud},
                                     {"wob", wob},
                                     {"modes", 3.0},
                                     {"planes", 2.0},
                                     {"elements_per_span", 8.0},
                                     {"axial_segments", 4.0},
                                     {"end_prestress", 1.0}};
  const RestRun held = run_between_unstrained_springs(p, "MultiSpanBha", 4);
  EXPECT_LT(held.axial_velocity, 1e-9);
  EXPECT_LT(held.lateral_momentum, 1e-9);
  EXPECT_LT(held.audit, 1e-9);
  const double wb = (kRho - rho_mud) * 9.80665 * pi * (Do * Do - Di * Di) / 4;
  ASSERT_EQ(held.segment_force.size(), 4u);
  for (int k = 1; k <= 4; ++k) {
    const double s_mid = L - (k - 0.5) * L / 4;
    EXPECT_NEAR(held.segment_force[static_cast<std::size_t>(k - 1)], wob - wb * s_mid, 1e-9 * wob) << "segment " << k;
  }
}

// Index of the state `name` ("q_<C>", "p_<I>", "q_<field>[k]": CompiledModel::state_name up to its blank).
std::size_t state_named(const CompiledModel& m, const std::string& name) {
  for (std::size_t i = 0; i < m.physical_state_count(); ++i)
    if (m.state_name(i).rfind(name + " ", 0) == 0) return i;
  ADD_FAILURE() << "no state " << name;
  return 0;
}

// int_a^b f by composite Simpson with 2n intervals.
template <class F>
double simpson(F&& f, double a, double b, int n = 2000) {
  const double h = (b - a) / (2 * n);
  double s = f(a) + f(b);
  for (int i = 1; i < 2 * n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

TEST(AxialLateralCoupling, EachRatioIsTheSegmentIntegralOfModeSlopeTimesDeflectionSlope) {
  // Sine modes on the pinned collar, phi_n = sin(n pi x / L): the MTF between mode c and segment k has
  // ratio -(G_k eta)_c = -int_k phi_c' w' dx, w' = sum_m phi_m' eta_m. Reference: that integral by
  // Simpson's rule here. Flow side: with the axial nodes at rest and mode c alone moving (eta_c' = 1),
  // q_k' is the ratio. Effort side: with every mode at rest, p_c' = -k_c eta_c + sum_k N_k int_k phi_c' w'.
  const int N = 5, S = 3;
  auto p = collar(1e5, N, S);
  p["mud_density"] = 0.0;
  Model model(p);
  auto m = model.compile({});
  const std::size_t n = m->state_size();
  std::vector<double> x(n, 0.0), xd(n);
  const double eta[N] = {0.03, -0.012, 0.007, 0.004, -0.0025};
  for (int c = 1; c <= N; ++c) x[state_named(*m, "q_span.mode" + std::to_string(c) + ".stiffness")] = eta[c - 1];
  const auto slope = [&](int mode, double s) { return mode * pi / kL * std::cos(mode * pi * s / kL); };
  const auto w_slope = [&](double s) {
    double w = 0;
    for (int c = 1; c <= N; ++c) w += eta[c - 1] * slope(c, s);
    return w;
  };
  const double h = kL / S;
  // Segment k (from the top) spans x in [L - k h, L - (k - 1) h].
  const auto integral = [&](int c, int k) {
    return simpson([&](double s) { return slope(c, s) * w_slope(s); }, kL - k * h, kL - (k - 1) * h);
  };
  double largest = 0;
  for (int c = 1; c <= N; ++c)
    for (int k = 1; k <= S; ++k) largest = std::max(largest, std::fabs(integral(c, k)));
  for (int c = 1; c <= N; ++c) {
    auto xc = x;
    xc[state_named(*m, "p_span.mode" + std::to_string(c) + ".mass")] = kM1;  // eta_c' = 1
    m->derivatives(0, xc.data(), xd.data());
    for (int k = 1; k <= S; ++k)
      EXPECT_NEAR(xd[state_named(*m, "q_span.axial.k" + std::to_string(k))], -integral(c, k), 1e-12 * largest)
          << "mode " << c << ", segment " << k;
  }
  const double q[S] = {2e-4, -1e-4, 3e-4}, K = kE * kA / h;
  for (int k = 1; k <= S; ++k) x[state_named(*m, "q_span.axial.k" + std::to_string(k))] = q[k - 1];
  m->derivatives(0, x.data(), xd.data());
  for (int c = 1; c <= N; ++c) {
    const double k_c = kL / 2 * kEI * std::pow(c * pi / kL, 4);
    double ref = -k_c * eta[c - 1];
    for (int k = 1; k <= S; ++k) ref += K * q[k - 1] * integral(c, k);
    EXPECT_NEAR(xd[state_named(*m, "p_span.mode" + std::to_string(c) + ".mass")], ref, 1e-10 * std::fabs(ref))
        << "mode " << c;
  }
}

TEST(AxialLateralCoupling, TwoPlaneShorteningRateIsTheRateOfTheShorteningOutput) {
  // FE modes, two planes: with the axial nodes at rest, sum_k q_k' = -d/dt sum_k s_k along the modal
  // velocities. Reference: the 'shortening' output (1/2 eta^T G_k eta summed over the segments, its own
  // dense product) by a central difference along eta', exact to rounding for a quadratic form.
  const int N = 4, S = 3;
  auto p = bha(0.0, N, S);
  p["planes"] = 2.0;
  Model model(p, {}, "MultiSpanBha");
  auto m = model.compile({"shortening"});
  const std::size_t n = m->state_size();
  std::vector<double> x(n, 0.0), xd(n), y(1), rate(2 * N);
  std::vector<std::size_t> eta(2 * N);
  for (int j = 0; j < 2 * N; ++j) {
    eta[j] = state_named(*m, "q_span.modes.stiffness[" + std::to_string(j + 1) + "]");
    x[eta[j]] = 0.01 * std::cos(1.0 + 2.3 * j);
    x[state_named(*m, "p_span." + std::string(j < N ? "x" : "y") + ".mode" + std::to_string(j % N + 1) + ".mass")] =
        50 * std::sin(0.5 + 1.7 * j);
  }
  m->derivatives(0, x.data(), xd.data());
  double rate_sum = 0;
  for (int k = 1; k <= S; ++k) rate_sum += xd[state_named(*m, "q_span.axial.k" + std::to_string(k))];
  const auto shortening_at = [&](double e) {
    auto xs = x;
    for (int j = 0; j < 2 * N; ++j) xs[eta[j]] += e * xd[eta[j]];
    m->sample_outputs(0, xs.data(), y.data());
    return y[0];
  };
  const double e = 1e-3, ref = (shortening_at(e) - shortening_at(-e)) / (2 * e);
  ASSERT_GT(std::fabs(ref), 0.0);
  EXPECT_NEAR(rate_sum, -ref, 1e-10 * std::fabs(ref));
}

TEST(AxialLateralCoupling, EquationsShowTheCouplingField) {
  auto p = collar(1e5, 2, 2);
  Model model(p);
  auto m = model.compile({});
  const std::string eq = m->equations_text();
  EXPECT_NE(eq.find("span.axial.f1.mode1"), std::string::npos) << eq;
  EXPECT_NE(eq.find("span.mode2.stiffness.state"), std::string::npos) << eq;
}

TEST(AxialLateralCoupling, AxialPortsNeedAxialSegments) {
  Model model(collar(0.0, 2, 0));
  EXPECT_THROW(model.span->port("top"), ModelError);
}

}  // namespace
}  // namespace drillbond
