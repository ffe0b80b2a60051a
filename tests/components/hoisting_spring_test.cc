#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/axial_rod.h"
#include "components/bit_rock.h"
#include "components/component.h"
#include "components/hoisting_spring.h"
#include "components/shock_sub.h"
#include "graph/compiled_model.h"

namespace drillbond {
namespace {

namespace dc = drillbond::components;
constexpr double kPi = std::numbers::pi;

[[maybe_unused]] inline LawPtr cst(double v) { return std::make_shared<ConstantLaw>(v); }
[[maybe_unused]] inline LawPtr expr(const std::string& s) {
  return std::make_shared<ExpressionLaw>(s, std::vector<std::string>{}, std::map<std::string, double>{});
}

// ---- test assembly helper (same in each axial component test) ----------------------------------
// Builds components the way the XML loader does: create (validated), use_port for every connection,
// pass initial displacements across connections, build, then one bond per connection.
struct Assembly {
  BondGraph g;
  std::vector<std::pair<std::string, std::unique_ptr<dc::Component>>> comps;
  struct Link { std::string from, to; };
  std::vector<Link> links;

  dc::Component& add(const std::string& type, const std::string& id, const std::map<std::string, double>& params) {
    std::map<std::string, dc::RawParameter> raw;
    for (const auto& [k, v] : params) raw[k] = dc::RawParameter{v, {}};
    comps.emplace_back(id, dc::create_component(type, id, {}, raw, {}));
    return *comps.back().second;
  }
  template <class T>
  T& get(const std::string& id) {
    for (auto& [i, c] : comps)
      if (i == id) return dynamic_cast<T&>(*c);
    throw std::runtime_error("no component " + id);
  }
  dc::Component* find(const std::string& id) {
    for (auto& [i, c] : comps)
      if (i == id) return c.get();
    return nullptr;
  }
  // Test-made element (a mass, a source) on its own, or on a 1-junction `id` when `junction`.
  void element(const std::string& id, ElementKind kind, LawPtr law, double x0 = 0.0) {
    Element e;
    e.id = id;
    e.kind = kind;
    e.law = std::move(law);
    if (kind == ElementKind::C || kind == ElementKind::I) e.initial_state = {x0};
    g.add_element(std::move(e));
  }
  // A point mass m [kg] on its own 1-junction `id` (element `id`.I).
  void mass(const std::string& id, double m, double p0 = 0.0) {
    element(id, ElementKind::One, nullptr);
    element(id + ".I", ElementKind::I, std::make_shared<LinearLaw>(1.0 / m, true), p0);
    g.add_bond(id, id + ".I");
  }
  void connect(const std::string& from, const std::string& to) { links.push_back({from, to}); }

  std::unique_ptr<CompiledModel> compile(const std::vector<std::pair<std::string, std::string>>& probes = {},
                                         bool audit = true) {
    struct End { std::string element; dc::Component* comp = nullptr; std::string port; };
    std::vector<std::pair<End, End>> ends;
    auto resolve = [&](const std::string& name) {
      End e;
      const auto dot = name.find('.');
      if (dot != std::string::npos)
        if (auto* c = find(name.substr(0, dot))) {
          e.comp = c;
          e.port = name.substr(dot + 1);
          e.element = c->use_port(e.port).element;
          return e;
        }
      e.element = name;
      return e;
    };
    for (const auto& l : links) ends.emplace_back(resolve(l.from), resolve(l.to));
    for (auto& [a, b] : ends) {
      if (a.comp && b.comp) {
        if (auto u = a.comp->initial_displacement(a.port)) b.comp->set_peer_initial_displacement(b.port, *u);
        if (auto u = b.comp->initial_displacement(b.port)) a.comp->set_peer_initial_displacement(a.port, *u);
      }
    }
    for (auto& [id, c] : comps) c->build(g);
    for (auto& [a, b] : ends) g.add_bond(a.element, b.element);
    std::vector<ProbeSpec> specs;
    for (const auto& [name, what] : probes) {
      const auto dot = what.find('.');
      ProbeSpec p;
      p.name = name;
      p.quantity = ProbeQuantity::Custom;
      p.custom = find(what.substr(0, dot))->output(what.substr(dot + 1));
      specs.push_back(std::move(p));
    }
    CompileOptions opt;
    opt.energy_audit = audit;
    return CompiledModel::compile(std::move(g), std::move(specs), opt);
  }
};

// Fixed-step RK4 from x (in place) over [t0, t0 + steps*h], calling cb(t, x) after every step.
template <class F>
void rk4_run(OdeSystem& sys, std::vector<double>& x, double t0, double h, long steps, F&& cb) {
  const std::size_t n = sys.state_size();
  std::vector<double> k1(n), k2(n), k3(n), k4(n), tmp(n);
  double t = t0;
  for (long s = 0; s < steps; ++s) {
    sys.derivatives(t, x.data(), k1.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    sys.derivatives(t + 0.5 * h, tmp.data(), k2.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    sys.derivatives(t + 0.5 * h, tmp.data(), k3.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
    sys.derivatives(t + h, tmp.data(), k4.data());
    for (std::size_t i = 0; i < n; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    t = t0 + static_cast<double>(s + 1) * h;
    cb(t, x);
  }
}

[[maybe_unused]] std::vector<double> initial(const OdeSystem& sys) {
  std::vector<double> x(sys.state_size());
  sys.initial_state(x.data());
  return x;
}

[[maybe_unused]] std::vector<double> outputs(CompiledModel& m, double t, const std::vector<double>& x) {
  std::vector<double> y(m.probe_count());
  m.sample_outputs(t, x.data(), y.data());
  return y;
}

// Jacobian of the physical states (quadratures dropped), by the compiled model's superposition.
[[maybe_unused]] Eigen::MatrixXd jacobian_of(CompiledModel& m) {
  const std::size_t n = m.state_size(), np = m.physical_state_count();
  std::vector<double> J(n * n), x(n, 0.0);
  if (!m.analytic_jacobian(0.0, x.data(), J.data())) throw std::runtime_error("model is not linear");
  Eigen::MatrixXd A(np, np);
  for (std::size_t r = 0; r < np; ++r)
    for (std::size_t c = 0; c < np; ++c) A(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = J[r * n + c];
  return A;
}

// Undamped/damped natural frequencies [Hz] of the oscillatory eigenvalue pairs, ascending
// (|Im lambda| / 2 pi of eigenvalues with Im > 0).
// The matrix is balanced first (Osborne's diagonal similarity): stiffnesses ~1e10 N/m next to
// inverse masses ~1e-3 1/kg make the unbalanced eigenproblem lose ~5 digits. Eigenvalues below
// 1e-6 of the largest are the zero modes (rigid body, displacement sensor) and are dropped.
[[maybe_unused]] std::vector<double> frequencies_hz(Eigen::MatrixXd A) {
  const Eigen::Index n = A.rows();
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = A.col(i).norm() - std::fabs(A(i, i)), r = A.row(i).norm() - std::fabs(A(i, i));
      if (c <= 0 || r <= 0) continue;
      const double f = std::sqrt(r / c);
      if (std::fabs(f - 1) < 1e-3) continue;
      A.row(i) /= f;
      A.col(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  std::vector<double> f;
  double lmax = 0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) lmax = std::max(lmax, std::abs(es.eigenvalues()[i]));
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const auto l = es.eigenvalues()[i];
    if (l.imag() > 1e-6 * lmax) f.push_back(l.imag() / (2 * std::numbers::pi));
  }
  std::sort(f.begin(), f.end());
  return f;
}

[[maybe_unused]] std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

// Constant force F (an Se pushing the hook down) on a massless hoist: c u' + k u = F, so
// u(t) = F/k (1 - exp(-k t / c)), static deflection F/k, hook load variation -> F.
TEST(HoistingSpring, StaticDeflectionUnderConstantForceMassless) {
  const double k = 1e7, c = 1e6, F = 3e5;
  Assembly a;
  a.add("HoistingSpring", "hoist", {{"stiffness", k}, {"damping", c}});
  a.element("load", ElementKind::Se, cst(F));
  a.connect("load", "hoist.port");
  auto m = a.compile({{"u", "hoist.displacement"}, {"hook", "hoist.hook_load_variation"}, {"v", "hoist.velocity"}});
  auto x = initial(*m);
  rk4_run(*m, x, 0.0, 1e-4, 500, [](double, const std::vector<double>&) {});
  auto y = outputs(*m, 0.05, x);
  EXPECT_NEAR(y[0], F / k * (1 - std::exp(-k * 0.05 / c)), 1e-12);
  EXPECT_NEAR(y[1], F, 1e-6);  // massless: the hook carries the whole force at every instant
  EXPECT_NEAR(y[2], F / c * std::exp(-k * 0.05 / c), 1e-9);
  rk4_run(*m, x, 0.05, 1e-4, 14500, [](double, const std::vector<double>&) {});
  y = outputs(*m, 1.5, x);
  EXPECT_NEAR(y[0], F / k * (1 - std::exp(-k * 1.5 / c)), 1e-12);
  EXPECT_NEAR(y[0], F / k, 1e-6 * F / k);  // static deflection F/k (e^-15 left)
}

// With a block mass m the same force gives the same static deflection F/k after the damped
// oscillation (w_n = sqrt(k/m), zeta = c/(2 sqrt(k m)) = 0.5) has died out, and the linear model's
// eigenvalues are -zeta w_n +- i w_n sqrt(1 - zeta^2).
TEST(HoistingSpring, StaticDeflectionAndEigenvaluesWithMass) {
  const double k = 1e7, m = 1e4, F = 3e5;
  const double wn = std::sqrt(k / m), c = 2 * 0.5 * std::sqrt(k * m);
  Assembly a;
  a.add("HoistingSpring", "hoist", {{"stiffness", k}, {"damping", c}, {"mass", m}});
  a.element("load", ElementKind::Se, cst(F));
  // Bond hoist -> Se (reversed on purpose): power e*v flows into the Se, so its effort F pushes the
  // hook UP; the physics is the same as a bond Se -> hoist with -F.
  a.connect("hoist.port", "load");
  auto model = a.compile({{"u", "hoist.displacement"}, {"hook", "hoist.hook_load_variation"}});
  auto x = initial(*model);
  rk4_run(*model, x, 0.0, 1e-3, 1000, [](double, const std::vector<double>&) {});  // zeta w_n t = 15.8
  const auto y = outputs(*model, 1.0, x);
  EXPECT_NEAR(y[0], -F / k, 1e-6 * F / k);
  EXPECT_NEAR(y[1], -F, 1e-6 * F);
  Eigen::EigenSolver<Eigen::MatrixXd> es(jacobian_of(*model), false);
  std::complex<double> l = es.eigenvalues()[0];
  if (l.imag() < 0) l = std::conj(l);
  EXPECT_NEAR(l.real(), -0.5 * wn, 1e-9 * wn);
  EXPECT_NEAR(l.imag(), wn * std::sqrt(0.75), 1e-9 * wn);
}

// Rod hung from the hoist, free at the bottom. Continuous rod u = U(x) e^{iwt}, beta = w / c,
// U = cos(beta (L - x)) (free bottom). Top: E A U'(0) = (k - m w^2) U(0) (spring and block mass)
// => beta L tan(beta L) = (k - m c^2 beta^2) L / (E A), first root in (0, pi/2).
double hung_rod_f1(double k, double m, double L, double EA, double c) {
  auto g = [&](double b) { return b * L * std::tan(b * L) - (k - m * c * c * b * b) * L / EA; };
  double lo = 1e-12, hi = kPi / (2 * L) * (1 - 1e-12);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * c / (2 * kPi);
}

TEST(HoistingSpring, HungRodFirstModeMatchesContinuousSolution) {
  const double L = 100, E = 207e9, rho = 7850, A = kPi * (0.2032 * 0.2032 - 0.0714 * 0.0714) / 4;
  const double EA = E * A, c = std::sqrt(E / rho), k = EA / L;
  const std::map<std::string, double> rod{{"length", L},          {"youngs_modulus", E},      {"density", rho},
                                          {"outer_diameter", 0.2032}, {"inner_diameter", 0.0714}, {"segments", 200}};
  // Massless hoist: spring-type port onto the rod's mass-type top.
  {
    Assembly a;
    a.add("HoistingSpring", "hoist", {{"stiffness", k}});
    a.add("AxialRod", "rod", rod);
    a.connect("hoist.port", "rod.top");
    auto model = a.compile();
    const double f = frequencies_hz(jacobian_of(*model))[0], fx = hung_rod_f1(k, 0, L, EA, c);
    std::printf("  massless hoist: f1 = %.6f Hz, continuous %.6f Hz\n", f, fx);
    EXPECT_NEAR(f / fx - 1, 0.0, 2e-5);
  }
  // Hoist with a 2000-kg block: mass-type port onto the rod's spring-type top.
  {
    auto r = rod;
    r["top_end"] = 1;
    Assembly a;
    a.add("HoistingSpring", "hoist", {{"stiffness", k}, {"mass", 2000.0}});
    a.add("AxialRod", "rod", r);
    a.connect("rod.top", "hoist.port");
    auto model = a.compile();
    const double f = frequencies_hz(jacobian_of(*model))[0], fx = hung_rod_f1(k, 2000, L, EA, c);
    std::printf("  2000-kg block:  f1 = %.6f Hz, continuous %.6f Hz\n", f, fx);
    EXPECT_NEAR(f / fx - 1, 0.0, 2e-5);
  }
}

TEST(HoistingSpring, ParameterAndPortValidation) {
  auto make = [](std::map<std::string, double> p) {
    return error_of([&] {
      Assembly a;
      a.add("HoistingSpring", "hoist", p);
      a.compile();
    });
  };
  EXPECT_NE(make({}).find("missing required parameter 'stiffness'"), std::string::npos);
  EXPECT_NE(make({{"stiffness", 0}}).find("'stiffness' = 0 must be > 0"), std::string::npos);
  EXPECT_NE(make({{"stiffness", 1e6}, {"damping", -1}}).find("'damping' = -1 must be >= 0"), std::string::npos);
  EXPECT_NE(make({{"stiffness", 1e6}, {"mass", -1}}).find("'mass' = -1 must be >= 0"), std::string::npos);
  EXPECT_NE(make({{"stiffness", 1e6}}).find("neither damping nor mass"), std::string::npos);
  EXPECT_EQ(make({{"stiffness", 1e6}, {"mass", 10}}), "");
  Assembly a;
  auto& h = a.add("HoistingSpring", "hoist", {{"stiffness", 1e6}});
  EXPECT_NE(error_of([&] { h.use_port("top"); }).find("has no port 'top' (ports: port)"), std::string::npos);
  h.use_port("port");
  EXPECT_NE(error_of([&] { h.use_port("port"); }).find("connected more than once"), std::string::npos);
  EXPECT_NE(error_of([&] { h.output("tension"); }).find("has no output 'tension'"), std::string::npos);
  EXPECT_EQ(*h.initial_displacement("port"), 0.0);
}

}  // namespace
}  // namespace drillbond
