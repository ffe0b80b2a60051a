// MassImbalance: F(t) = m_e e Omega^2 cos(Omega t + phase) driving a free mass, checked against the
// integrated closed form v(t) = F0/(M Omega) (sin(Omega t + phase) - sin(phase)); power and energy.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "components/component.h"
#include "components/mass_imbalance.h"
#include "graph/compiled_model.h"

namespace drillbond {
namespace {

// ---- test assembly: what the XML layer does, in C++ (create, use_port, initial displacement,
// build, connection bonds, custom probes, compile) --------------------------------------------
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

constexpr double pi = std::numbers::pi;

TEST(MassImbalance, ForceOnFreeMassMatchesClosedForm) {
  // m_e = 2 kg at e = 5 cm, 120 rpm: Omega = 4 pi rad/s, F0 = m_e e Omega^2 = 15.791 N.
  const double me = 2.0, ecc = 0.05, rpm = 120.0, phase = 0.3, M = 50.0;
  const double W = rpm * 2 * pi / 60, F0 = me * ecc * W * W;
  Assembly a;
  auto& unb = a.add("MassImbalance", "unb", {{"mass", me}, {"eccentricity", ecc}, {"rpm", rpm}, {"phase", phase}});
  EXPECT_NEAR(dynamic_cast<dc::MassImbalance&>(unb).force_amplitude(), F0, 1e-13 * F0);
  EXPECT_NEAR(F0, 15.7914, 1e-4);
  a.graph.add_element(plain("M", ElementKind::I, std::make_shared<LinearLaw>(1 / M, true), {0.0}));
  a.graph.add_element(plain("v", ElementKind::One));
  a.graph.add_bond("v", "M");
  a.connect("unb.port", "v");
  a.probe("F", "unb", "force");
  a.probe("P", "unb", "power");
  auto m = a.compile();
  EXPECT_TRUE(m->is_linear());  // a time-varying source keeps the model affine
  double ferr = 0, verr = 0, perr = 0;
  const auto x = run_rk4(*m, 1.3, 13000, 10, [&](double t, const double* xs) {
    const auto o = outputs_at(*m, t, xs);
    const double F = F0 * std::cos(W * t + phase), v = F0 / (M * W) * (std::sin(W * t + phase) - std::sin(phase));
    ferr = std::max(ferr, std::fabs(o[0] - F));
    verr = std::max(verr, std::fabs(xs[0] / M - v));
    perr = std::max(perr, std::fabs(o[1] - F * v));
  });
  EXPECT_LT(ferr, 1e-13 * F0);
  EXPECT_LT(verr, 1e-11 * F0 / (M * W));
  EXPECT_LT(perr, 1e-11 * F0 * F0 / (M * W));
  // All supplied work is kinetic energy: E_supplied = M v^2 / 2.
  const auto audit = m->energy_audit(1.3, x.data());
  EXPECT_NEAR(audit.supplied, 0.5 * x[0] * x[0] / M, 1e-12 * F0 * F0 / (M * W * W));
  EXPECT_EQ(m->graph().element(*m->graph().find("unb")).law->describe({}), "15.7914 * cos(12.5664 * t + 0.3)");
}

TEST(MassImbalance, Errors) {
  const auto make = [](std::map<std::string, double> p) {
    std::map<std::string, dc::RawParameter> raw;
    for (const auto& [k, v] : p) raw[k] = dc::RawParameter{v, {}};
    return dc::create_component("MassImbalance", "unb", {"m.xml", 2}, raw, {});
  };
  std::string e = error_of([&] { make({{"mass", 1.0}, {"eccentricity", 0.1}}); });
  EXPECT_TRUE(contains(e, "missing required parameter 'rpm' [rev/min]")) << e;
  e = error_of([&] { make({{"mass", -1.0}, {"eccentricity", 0.1}, {"rpm", 60.0}}); });
  EXPECT_TRUE(contains(e, "parameter 'mass' = -1 must be >= 0 kg")) << e;
  auto c = make({{"mass", 1.0}, {"eccentricity", 0.1}, {"rpm", 60.0}});
  BondGraph g;
  e = error_of([&] { c->build(g); });
  EXPECT_TRUE(contains(e, "component 'unb': port 'port' is not connected")) << e;
  e = error_of([&] { c->use_port("bha"); });
  EXPECT_TRUE(contains(e, "has no port 'bha' (ports: port)")) << e;
  c->use_port("port");
  e = error_of([&] { c->use_port("port"); });
  EXPECT_TRUE(contains(e, "connected more than once")) << e;
  e = error_of([&] { c->output("torque"); });
  EXPECT_TRUE(contains(e, "has no output 'torque' (outputs: force, power)")) << e;
  e = error_of([&] {
    std::map<std::string, dc::RawParameter> raw{{"mass", {1.0, {}}}, {"eccentricity", {0.1, {}}}, {"rpm", {6.0, {}}}};
    dc::create_component("MassImbalance", "unb", {}, raw, {{"p", 1.0, {"m.xml", 5}}});
  });
  EXPECT_TRUE(contains(e, "takes no <point> children")) << e;
}

}  // namespace
}  // namespace drillbond
