#include "components/mass_imbalance.h"

#include <cmath>
#include <numbers>
#include <sstream>

namespace drillbond::components {

void CosineForceLaw::evaluate(const double*, double* out, const LawContext& ctx) const {
  out[0] = a_ * std::cos(w_ * ctx.t + phi_);
}

std::string CosineForceLaw::describe(const std::vector<std::string>&) const {
  return format_number(a_) + " * cos(" + format_number(w_) + " * t + " + format_number(phi_) + ")";
}

MassImbalance::MassImbalance(const ComponentArgs& a)
    : ForceSource(a, {"port"}, "connect it to a span point: <connect from=\"" + a.id + ".port\" to=\"span.point\"/>"),
      m_(a.get("mass")),
      e_(a.get("eccentricity")),
      omega_(a.find("rpm").value_or(0.0) * 2.0 * std::numbers::pi / 60.0),
      phi_(a.get("phase")),
      rpm_given_(a.find("rpm").has_value()) {}

LawPtr MassImbalance::force_law(const std::string&) const {
  return std::make_shared<CosineForceLaw>(force_amplitude(), omega_, phi_);
}

PortRef MassImbalance::port(const std::string& port) const {
  if (port == "spin") return PortRef{SpinCoupledUnbalance::spin_element(id()), port};
  if (port != "port") unknown_port(port, {"port", "spin"});
  return ForceSource::port(port);
}

void MassImbalance::build(const BuildContext& ctx) {
  if (!ctx.connected("spin")) {
    if (!rpm_given_) fail(SpinCoupledUnbalance::missing_rpm_message(id()));
    ForceSource::build(ctx);
    return;
  }
  if (!ctx.connected("port"))
    fail("port 'port' is not connected; connect it to a span point: <connect from=\"" + id() +
         ".port\" to=\"span.point\"/>");
  spin_.emplace(id(), where(), m_ * e_);
  spin_->build(ctx.graph(), {{"port", source_element("port"), phi_}});
}

std::shared_ptr<OutputFunction> MassImbalance::output(const std::string& name) const {
  if (!spin_) return ForceSource::output(name);
  if (auto out = spin_->output(name, true)) return out;
  unknown_output(name, {"force", "power", "angle", "angular_velocity", "torque"});
}

std::vector<std::string> MassImbalance::notes() const {
  if (spin_ && rpm_given_)
    return {"rpm is not used: the spin port is connected, the unbalance turns with that rotation"};
  return {};
}

ComponentInfo MassImbalance::info() {
  ComponentInfo info;
  info.type = "MassImbalance";
  info.summary =
      "Rotating mass unbalance in one lateral plane: F(t) = mass eccentricity Omega^2 cos(Omega t + phase), "
      "Omega = 2 pi rpm / 60, at a span point (an effort source); with the spin port connected Omega and the angle "
      "come from that rotation, which carries the reaction torque.";
  const double inf = 1e300;
  info.parameters = {
      {"mass", "kg", "unbalanced mass m_e", std::nullopt, 0, inf},
      {"eccentricity", "m", "radius e of the unbalanced mass from the rotation axis", std::nullopt, 0, inf},
      {"rpm", "rev/min", "rotary speed N; Omega = 2 pi N / 60 (required unless the spin port is connected)",
       std::nullopt, 0, inf, false, false, true},
      {"phase", "rad", "angle of the unbalance from the model plane at t = 0", 0.0},
  };
  info.ports = {{"port", PortDomain::Lateral, PortEnd::SpringLike,
                 "an Se whose effort is F(t); connect it into a span point: <connect from=\"unb.port\" "
                 "to=\"span.point\"/> (then F > 0 pushes the point toward +w); an unbalance drives one point"},
                {"spin", PortDomain::Rotational, PortEnd::SpringLike,
                 "optional: 1-junction at the angular velocity Omega of the rotation carrying the unbalance; "
                 "effort = the reaction torque m_e e Omega w' cos(theta + phase). Connected, F = m_e e Omega^2 "
                 "cos(theta + phase) with theta = integral of Omega: <connect from=\"pipe.bottom\" to=\"unb.spin\"/>"}};
  info.outputs = {
      {"force", "N", "F(t), the source's effort"},
      {"power", "W", "power delivered into the string, F(t) times the point velocity"},
      {"angle", "rad", "the rotation angle theta, 0 at t = 0 (spin connected)"},
      {"angular_velocity", "rad/s", "the angular velocity Omega of the rotation (spin connected)"},
      {"torque", "N*m", "reaction torque the unbalance exerts against the rotation (spin connected)"},
  };
  info.example = {{{"mass", 2.0}, {"eccentricity", 0.05}, {"rpm", 120.0}}, {}};
  return info;
}

}  // namespace drillbond::components
