// RadialContact: the two-plane wall law at known points, the friction sign, and the energy balance of a
// lossless two-plane BHA whirling against the wall (energy audit of the compiled model, local RK4).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "components/component.h"
#include "components/multi_span_bha.h"
#include "components/radial_contact.h"
#include "graph/compiled_model.h"

namespace drillbond {
namespace {

namespace dc = drillbond::components;

struct Assembly {
  struct Conn {
    std::string from, to;  // "comp.port", or a raw element id in `graph` (no '.' lookup then)
  };
  std::vector<std::pair<std::string, std::unique_ptr<dc::Component>>> parts;
  std::vector<Conn> conns;
  std::vector<ProbeSpec> probes;
  BondGraph graph;  // tests may add plain elements here before compile()

  dc::Component& add(const std::string& type, const std::string& id, const std::map<std::string, double>& params,
                     std::vector<dc::PointSpec> points = {}) {
    std::map<std::string, dc::RawParameter> raw;
    for (const auto& [k, v] : params) raw[k] = dc::RawParameter{v, {}};
    parts.emplace_back(id, dc::create_component(type, id, {}, raw, std::move(points)));
    return *parts.back().second;
  }
  template <class T>
  T& get(const std::string& id) {
    for (auto& [name, c] : parts)
      if (name == id) return dynamic_cast<T&>(*c);
    throw std::runtime_error("no component " + id);
  }
  void connect(const std::string& from, const std::string& to) { conns.push_back({from, to}); }
  void probe(const std::string& name, const std::string& comp, const std::string& out) {
    for (auto& [id, c] : parts)
      if (id == comp) {
        ProbeSpec p;
        p.name = name;
        p.quantity = ProbeQuantity::Custom;
        p.custom = c->output(out);
        probes.push_back(p);
        return;
      }
    throw std::runtime_error("no component " + comp);
  }
  dc::Component* find(const std::string& id) {
    for (auto& [name, c] : parts)
      if (name == id) return c.get();
    return nullptr;
  }
  std::unique_ptr<CompiledModel> compile(bool audit = true) {
    struct End {
      dc::Component* comp = nullptr;
      std::string port;
      dc::PortRef ref;
    };
    const auto resolve = [&](const std::string& s) {
      End e;
      const auto dot = s.find('.');
      if (dot != std::string::npos) e.comp = find(s.substr(0, dot));
      if (e.comp) {
        e.port = s.substr(dot + 1);
        e.ref = e.comp->use_port(e.port);
      } else {
        e.ref.element = s;
      }
      return e;
    };
    std::vector<std::pair<End, End>> ends;
    for (const auto& c : conns) ends.emplace_back(resolve(c.from), resolve(c.to));
    for (auto& [a, b] : ends) {
      if (a.comp && b.comp && a.ref.has_displacement)
        if (auto d = a.comp->initial_displacement(a.port)) b.comp->set_peer_initial_displacement(b.port, *d);
      if (a.comp && b.comp && b.ref.has_displacement)
        if (auto d = b.comp->initial_displacement(b.port)) a.comp->set_peer_initial_displacement(a.port, *d);
    }
    for (auto& [id, c] : parts) c->build(graph);
    for (auto& [a, b] : ends) graph.add_bond(a.ref.element, b.ref.element);
    CompileOptions o;
    o.energy_audit = audit;
    return CompiledModel::compile(std::move(graph), probes, o);
  }
};

// Classical RK4 with fixed step h; calls sample(t, x) at t = 0 and every `every` steps.
template <class F>
std::vector<double> run_rk4(OdeSystem& sys, double t_end, long steps, long every, F&& sample) {
  const std::size_t n = sys.state_size();
  std::vector<double> x(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
  sys.initial_state(x.data());
  const double h = t_end / static_cast<double>(steps);
  sample(0.0, x.data());
  for (long s = 0; s < steps; ++s) {
    const double t = static_cast<double>(s) * h;
    sys.derivatives(t, x.data(), k1.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    sys.derivatives(t + 0.5 * h, tmp.data(), k2.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    sys.derivatives(t + 0.5 * h, tmp.data(), k3.data());
    for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
    sys.derivatives(t + h, tmp.data(), k4.data());
    for (std::size_t i = 0; i < n; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    if ((s + 1) % every == 0) sample(static_cast<double>(s + 1) * h, x.data());
  }
  return x;
}

[[maybe_unused]] std::vector<double> outputs_at(CompiledModel& m, double t, const double* x) {
  std::vector<double> out(m.probe_count());
  m.sample_outputs(t, x, out.data());
  return out;
}

[[maybe_unused]] Element plain(const std::string& id, ElementKind kind, LawPtr law = nullptr, std::vector<double> x0 = {}) {
  Element e;
  e.id = id;
  e.kind = kind;
  e.law = std::move(law);
  e.initial_state = std::move(x0);
  return e;
}

[[maybe_unused]] bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(no error)";
}
// -------------------------------------------------------------------------------------------------

struct Registered {
  Registered() {
    dc::register_multi_span_bha();
    dc::register_radial_contact();
  }
} registered;

TEST(RadialContact, ForceAlongRadiusAndEnergy) {
  // c = 10 mm, K = 1e7 N/m^1.5; at (30, 40) mm: r = 50 mm, delta = 40 mm, F = 1e7 * 0.04^1.5 = 8e4 N.
  const dc::RadialContactLaw law(0.01, 1e7, 1.5);
  const double q[2] = {0.03, 0.04};
  double e[2];
  law.evaluate(q, e, {});
  EXPECT_NEAR(e[0], 8e4 * 0.6, 1e-6);
  EXPECT_NEAR(e[1], 8e4 * 0.8, 1e-6);
  EXPECT_NEAR(law.stored_energy(q, {}), 1e7 / 2.5 * std::pow(0.04, 2.5), 1e-9);
  // The Law default (numerical line integral) agrees with the closed form: the field is conservative.
  EXPECT_NEAR(law.Law::stored_energy(q, {}), law.stored_energy(q, {}), 1e-6 * law.stored_energy(q, {}));
  const double inside[2] = {0.006, -0.007};
  law.evaluate(inside, e, {});
  EXPECT_EQ(e[0], 0.0);
  EXPECT_EQ(e[1], 0.0);
  double g;
  law.event_functions(q, &g, {});
  EXPECT_NEAR(g, 0.04, 1e-15);
}

TEST(RadialContact, FrictionOpposesSurfaceSliding) {
  // Contact at +x, collar turning counter-clockwise (x -> y): its surface moves +y against the wall,
  // so the wall's friction on the string points -y (e, the string's force on the wall, is +y):
  // this is what drives backward whirl. A whirl velocity faster than -r_c Omega reverses it.
  const double rc = 0.1016, omega = 120 * 2 * std::numbers::pi / 60;
  const dc::RadialFrictionLaw f("w", 0.01, 1e7, 1.0, 0.3, rc, omega, 1e-4);
  double e[2];
  f.force(0.02, 0.0, 0.0, 0.0, e);  // F_n = 1e5 N
  EXPECT_NEAR(e[0], 0.0, 1e-9);
  EXPECT_NEAR(e[1], 0.3 * 1e5, 1e-6);
  f.force(0.02, 0.0, 0.0, -2 * rc * omega, e);  // sliding reversed
  EXPECT_NEAR(e[1], -0.3 * 1e5, 1e-6);
  f.force(0.0, -0.02, 0.0, 0.0, e);  // contact at -y: tangent (1, 0)
  EXPECT_NEAR(e[0], 0.3 * 1e5, 1e-6);
  f.force(0.005, 0.0, 0.0, 0.0, e);  // no contact, no friction
  EXPECT_EQ(e[0], 0.0);
  EXPECT_EQ(e[1], 0.0);
}

std::map<std::string, double> bha_params() {
  return {{"section1_length", 20.0}, {"section1_outer_diameter", 0.2032}, {"section1_inner_diameter", 0.0714},
          {"include_weight", 0.0},   {"modes", 3.0},                      {"elements_per_span", 20.0},
          {"initial_amplitude", 0.02}, {"initial_velocity_y", 0.05}};
}

TEST(RadialContact, LosslessWhirlConservesEnergy) {
  Assembly a;
  a.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  a.add("RadialContact", "wall", {{"clearance", 0.01}, {"stiffness", 1e8}, {"exponent", 1.5}});
  a.connect("bha.mid.x", "wall.x");
  a.connect("bha.mid.y", "wall.y");
  a.probe("r", "wall", "radial_deflection");
  a.probe("F", "wall", "force");
  a.probe("in", "wall", "in_contact");
  a.probe("theta", "wall", "orbit_angle");
  a.probe("rb", "bha", "mid.radial");
  auto m = a.compile();
  EXPECT_FALSE(m->is_linear());
  EXPECT_EQ(m->event_count(), 1u);
  std::vector<double> x0(m->state_size());
  m->initial_state(x0.data());
  const double E0 = m->stored_energy(0, x0.data());
  double worst = 0, maxF = 0, contacts = 0, r_err = 0;
  run_rk4(*m, 2.0, 200000, 100, [&](double t, const double* x) {
    const auto au = m->energy_audit(t, x);
    worst = std::max(worst, std::fabs(au.residual));
    const auto o = outputs_at(*m, t, x);
    maxF = std::max(maxF, o[1]);
    contacts += o[2];
    r_err = std::max(r_err, std::fabs(o[0] - o[4]));
  });
  std::printf("E0 = %.6g J, worst residual %.3g J, max contact force %.4g N, samples in contact %g\n", E0, worst, maxF, contacts);
  EXPECT_GT(maxF, 0.0);
  EXPECT_GT(contacts, 0.0);
  EXPECT_LT(worst, 1e-6 * E0);
  EXPECT_LT(r_err, 1e-15);  // the wall's states are the point's displacement
}

TEST(RadialContact, FrictionDissipatesWithoutRotation) {
  Assembly a;
  a.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  a.add("RadialContact", "wall", {{"clearance", 0.01}, {"stiffness", 1e8}, {"friction", 0.3}, {"friction_velocity", 1e-3}});
  a.connect("bha.mid.x", "wall.x");
  a.connect("bha.mid.y", "wall.y");
  a.probe("P", "wall", "friction_power");
  auto m = a.compile();
  double minP = 0, worst = 0, Ed = 0;
  std::vector<double> x0(m->state_size());
  m->initial_state(x0.data());
  const double E0 = m->stored_energy(0, x0.data());
  run_rk4(*m, 1.0, 200000, 100, [&](double t, const double* x) {
    minP = std::min(minP, outputs_at(*m, t, x)[0]);
    const auto au = m->energy_audit(t, x);
    worst = std::max(worst, std::fabs(au.residual));
    Ed = au.dissipated;
  });
  EXPECT_GE(minP, 0.0);  // Omega = 0: friction only takes power
  EXPECT_GT(Ed, 0.0);
  EXPECT_LT(worst, 1e-6 * E0);
  std::printf("friction dissipated %.4g J of %.4g J, residual %.3g J\n", Ed, E0, worst);
}

TEST(RadialContact, StartsFromPeerDisplacementAndNeedsBothPorts) {
  Assembly a;
  a.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  a.add("RadialContact", "wall", {{"clearance", 0.01}, {"stiffness", 1e8}});
  a.connect("bha.mid.x", "wall.x");
  a.connect("bha.mid.y", "wall.y");
  auto m = a.compile();
  std::vector<double> x0(m->state_size());
  m->initial_state(x0.data());
  const auto i = ModelLayout(*m).state_index("wall.wall", 0);
  EXPECT_NEAR(x0[i], 0.02 * a.get<dc::MultiSpanBha>("bha").shape(1, 10.0), 1e-15);
  EXPECT_FALSE(a.get<dc::RadialContact>("wall").notes().empty());  // starts in contact (20 mm > 10 mm)
  Assembly b;
  b.add("MultiSpanBha", "bha", bha_params(), {{"mid", 10.0, {}}});
  b.add("RadialContact", "wall", {{"clearance", 0.01}, {"stiffness", 1e8}});
  b.connect("bha.mid.x", "wall.x");
  EXPECT_TRUE(contains(error_of([&] { b.compile(); }), "port 'y' is not connected"));
}

}  // namespace
}  // namespace drillbond
