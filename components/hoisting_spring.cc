#include "components/hoisting_spring.h"

#include <memory>

namespace drillbond::components {

namespace {

// Sum of the efforts on the bonds of the listed elements (spring + damper force).
class EffortSumOutput final : public OutputFunction {
 public:
  explicit EffortSumOutput(std::vector<std::string> elements) : elements_(std::move(elements)) {}
  void bind(const ModelLayout& layout) override {
    slots_.clear();
    for (const auto& e : elements_) slots_.push_back(layout.effort_slot(e, 0));
  }
  double value(const RunView& run) const override {
    double s = 0.0;
    for (auto k : slots_) s += run.vars[k];
    return s;
  }

 private:
  std::vector<std::string> elements_;
  std::vector<std::size_t> slots_;
};

}  // namespace

HoistingSpring::HoistingSpring(const ComponentArgs& args) : Component(args) {
  k_ = args.get("stiffness");
  c_ = args.get("damping");
  m_ = args.get("mass");
  u0_ = args.get("initial_displacement");
  feed_ = args.get("feed_rate");
}

PortRef HoistingSpring::port(const std::string& port) const {
  if (port != "port") unknown_port(port, {"port"});
  // With a mass the hook's junction carries an inertia and sets the velocity.
  return PortRef{port_junction(), port, m_ > 0.0 ? PortEnd::MassLike : PortEnd::SpringLike};
}

std::optional<double> HoistingSpring::initial_displacement(const std::string& port, const BuildContext&) const {
  if (port == "port") return u0_;
  return std::nullopt;
}

void HoistingSpring::build(const BuildContext& ctx) {
  BondGraph& g = ctx.graph();
  const auto& w = where();
  g.add_element(make_element(port_junction(), ElementKind::One, id(), w));
  // Spring and damper deflect at the hook velocity, or at v - V when the ground end is lowered at V.
  std::string deflection = port_junction();
  if (feed_ != 0.0) {
    deflection = spring_junction();
    g.add_element(make_element(feed_junction(), ElementKind::Zero, id(), w));
    g.add_element(make_element(spring_junction(), ElementKind::One, id(), w));
    g.add_element(make_element(feed_source(), ElementKind::Sf, id(), w, std::make_shared<ConstantLaw>(-feed_)));
    g.add_bond(port_junction(), feed_junction(), w);
    g.add_bond(feed_source(), feed_junction(), w);
    g.add_bond(feed_junction(), spring_junction(), w);
  }
  Element spring = make_element(spring_element(), ElementKind::C, id(), w, std::make_shared<LinearLaw>(k_));
  spring.initial_state = {u0_};
  g.add_element(std::move(spring));
  g.add_bond(deflection, spring_element(), w);
  if (c_ > 0.0) {
    g.add_element(make_element(damper_element(), ElementKind::R, id(), w, std::make_shared<LinearLaw>(c_)));
    g.add_bond(deflection, damper_element(), w);
  }
  if (m_ > 0.0) {
    Element mass = make_element(mass_element(), ElementKind::I, id(), w, std::make_shared<LinearLaw>(1.0 / m_, true));
    mass.initial_state = {0.0};
    g.add_element(std::move(mass));
    g.add_bond(port_junction(), mass_element(), w);
  }
  if (!ctx.connected("port") && c_ == 0.0 && m_ == 0.0)
    fail("is not connected and has neither damping nor mass: a lone spring has no dynamics");
}

std::shared_ptr<OutputFunction> HoistingSpring::output(const std::string& name) const {
  if (name == "hook_load_variation") {
    std::vector<std::string> parts{spring_element()};
    if (c_ > 0.0) parts.push_back(damper_element());
    return std::make_shared<EffortSumOutput>(std::move(parts));
  }
  if (name == "displacement")
    return std::make_shared<LinearStateOutput>(std::vector<std::string>{spring_element()}, std::vector<double>{1.0});
  if (name == "velocity") {
    // The feed junction's first bond comes from the hook.
    if (feed_ != 0.0) return std::make_shared<BondVariableOutput>(feed_junction(), BondVariableOutput::Which::Flow);
    return std::make_shared<BondVariableOutput>(spring_element(), BondVariableOutput::Which::Flow);
  }
  unknown_output(name, {"hook_load_variation", "displacement", "velocity"});
}

std::vector<ReactionReport> HoistingSpring::reactions() const {
  return {{id(), std::nullopt, "port", nullptr, output("hook_load_variation"), output("displacement"),
           "hook load variation (tension positive)"}};
}

ComponentInfo HoistingSpring::info() {
  ComponentInfo info;
  info.type = "HoistingSpring";
  info.summary =
      "Surface boundary: hook/derrick/drill-line stiffness k and damping c to ground, optional top-drive/"
      "travelling-block mass m, at port 'port' (connect it to the top of the string). Displacement positive "
      "downward from the static hook position.";
  info.parameters = {
      {"stiffness", "N/m", "axial stiffness k of hook, derrick and drill line in series", std::nullopt, 0.0, 1e300,
       true, false},
      {"damping", "N*s/m", "viscous damping c to ground (0 = none)", 0.0, 0.0, 1e300, false, false},
      {"mass", "kg", "top-drive / travelling-block mass m (0 = none: the port is then spring-like)", 0.0, 0.0, 1e300,
       false, false},
      {"initial_displacement", "m", "hook displacement at t = 0 (downward positive, from static equilibrium)", 0.0,
       -1e300, 1e300, false, false},
      {"feed_rate", "m/s",
       "rate V at which the ground end of the spring is lowered (the driller feeding the string while drilling; 0 = "
       "fixed); spring and damper then act on the deflection u - V t",
       0.0, -1e300, 1e300, false, false},
  };
  info.ports = {
      {"port", PortDomain::Axial, PortEnd::ByParameters,
       "the hook, a 1-junction: flow = downward hook velocity; effort on a bond from the hoist into the string = "
       "compressive force the hook applies (minus the tension variation). Either connection direction works. "
       "With mass = 0 it is spring-like (it sets the force: connect a mass-like end, e.g. an AxialRod end); with "
       "mass > 0 mass-like (connect an AxialRod end, which then becomes spring-type, or a ShockSub)."},
  };
  info.outputs = {
      {"hook_load_variation", "N", "k*u + c*u': change of the hook load (tension) from its static value"},
      {"displacement", "m", "hook displacement u, downward positive (with a feed rate V: the deflection u - V t)"},
      {"velocity", "m/s", "hook velocity u', downward positive"},
  };
  info.example = {{{"stiffness", 5e7}, {"damping", 1e5}}, {}};
  return info;
}

}  // namespace drillbond::components
