#include "components/unbalance_coupling.h"

#include <cmath>
#include <stdexcept>

namespace drillbond::components {

UnbalanceCouplingLaw::UnbalanceCouplingLaw(std::string angle_element, double mass_radius,
                                           std::vector<double> plane_phases)
    : Law(plane_phases.size() + 1, plane_phases.size() + 1),
      angle_(std::move(angle_element)),
      me_(mass_radius),
      phases_(std::move(plane_phases)) {}

LawPtr UnbalanceCouplingLaw::bind(const StateResolver& states) const {
  const auto theta = states.find_state(angle_ + ".state");
  if (!theta) throw std::invalid_argument("unbalance coupling law cannot find the angle state of '" + angle_ + "'");
  auto bound = std::make_shared<UnbalanceCouplingLaw>(*this);
  bound->itheta_ = *theta;
  return bound;
}

void UnbalanceCouplingLaw::evaluate(const double* in, double* out, const LawContext& ctx) const {
  const std::size_t n = phases_.size();
  const double theta = ctx.x[itheta_], omega = in[n];
  double torque = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double u = std::cos(theta + phases_[k]);
    out[k] = -me_ * omega * omega * u;
    torque += me_ * omega * in[k] * u;
  }
  out[n] = torque;
}

std::string UnbalanceCouplingLaw::describe(const std::vector<std::string>& names) const {
  const std::size_t n = phases_.size();
  const auto name = [&](std::size_t k) { return k < names.size() ? names[k] : "f" + std::to_string(k + 1); };
  const std::string me = format_number(me_), w = name(n);
  std::string forces, torque;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string u = "cos(" + angle_ + ".state + " + format_number(phases_[k]) + ")";
    forces += (k ? ", " : "") + ("-" + me + " * " + w + "^2 * " + u);
    torque += (k ? " + " : "") + (name(k) + " * " + u);
  }
  return "(" + forces + ", " + me + " * " + w + " * (" + torque + "))";
}

void SpinCoupledUnbalance::build(BondGraph& g, std::vector<Plane> planes) {
  planes_ = std::move(planes);
  const std::string spin = spin_element(owner_);
  g.add_element(make_element(spin, ElementKind::One, owner_, where_));
  // Angle sensor: a C with a zero law integrates Omega into theta and exerts no torque.
  g.add_element(make_element(angle_element(), ElementKind::C, owner_, where_, std::make_shared<LinearLaw>(0.0)));
  g.add_bond(spin, angle_element(), where_);
  std::vector<double> phases;
  for (const auto& p : planes_) phases.push_back(p.phase);
  g.add_element(make_element(coupling_element(), ElementKind::RField, owner_, where_,
                             std::make_shared<UnbalanceCouplingLaw>(angle_element(), me_, phases)));
  for (const auto& p : planes_) {
    g.add_element(make_element(p.element, ElementKind::One, owner_, where_));
    g.add_bond(p.element, coupling_element(), where_);
  }
  g.add_bond(spin, coupling_element(), where_);
}

std::shared_ptr<OutputFunction> SpinCoupledUnbalance::output(const std::string& name, bool single_port) const {
  using W = BondVariableOutput::Which;
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    const std::string suffix = single_port ? "" : "_" + planes_[k].port;
    // The field's effort at plane k is minus the force pushed into the point, its power minus the power
    // delivered there (its bonds point into the field).
    if (name == "force" + suffix) return std::make_shared<BondVariableOutput>(coupling_element(), W::Effort, -1.0, k);
    if (name == "power" + suffix) return std::make_shared<BondVariableOutput>(coupling_element(), W::Power, -1.0, k);
  }
  if (name == "angle")
    return std::make_shared<LinearStateOutput>(std::vector<std::string>{angle_element()}, std::vector<double>{1.0});
  if (name == "angular_velocity")
    return std::make_shared<BondVariableOutput>(coupling_element(), W::Flow, 1.0, planes_.size());
  if (name == "torque") return std::make_shared<BondVariableOutput>(coupling_element(), W::Effort, 1.0, planes_.size());
  return nullptr;
}

}  // namespace drillbond::components
