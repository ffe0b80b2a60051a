#include "components/rotating_unbalance.h"

#include <cmath>
#include <numbers>

#include "components/mass_imbalance.h"  // CosineForceLaw

namespace drillbond::components {

RotatingUnbalance::RotatingUnbalance(const ComponentArgs& a)
    : ForceSource(a, {"x", "y"}, "<connect from=\"" + a.id + ".x\" to=\"bha.p.x\"/> (and .y)"),
      m_(a.get("mass")),
      e_(a.get("eccentricity")),
      omega_(a.find("rpm").value_or(0.0) * 2.0 * std::numbers::pi / 60.0),
      phi_(a.get("phase")),
      rpm_given_(a.find("rpm").has_value()) {}

LawPtr RotatingUnbalance::force_law(const std::string& port) const {
  // F_y = A sin(a) = A cos(a - pi/2)
  return std::make_shared<CosineForceLaw>(force_amplitude(), omega_, phi_ - (port == "y" ? std::numbers::pi / 2 : 0.0));
}

PortRef RotatingUnbalance::port(const std::string& port) const {
  if (port == "spin") return PortRef{SpinCoupledUnbalance::spin_element(id()), port};
  if (port != "x" && port != "y") unknown_port(port, {"x", "y", "spin"});
  return ForceSource::port(port);
}

void RotatingUnbalance::build(const BuildContext& ctx) {
  if (!ctx.connected("spin")) {
    if (!rpm_given_) fail(SpinCoupledUnbalance::missing_rpm_message(id()));
    ForceSource::build(ctx);
    return;
  }
  std::vector<SpinCoupledUnbalance::Plane> planes;
  // F_y = A sin(a) = A cos(a - pi/2)
  if (ctx.connected("x")) planes.push_back({"x", source_element("x"), phi_});
  if (ctx.connected("y")) planes.push_back({"y", source_element("y"), phi_ - std::numbers::pi / 2});
  if (planes.empty())
    fail("ports 'x' and 'y' are not connected: <connect from=\"" + id() + ".x\" to=\"bha.p.x\"/> (and .y)");
  spin_.emplace(id(), where(), m_ * e_);
  spin_->build(ctx.graph(), std::move(planes));
}

std::shared_ptr<OutputFunction> RotatingUnbalance::output(const std::string& name) const {
  if (!spin_) return ForceSource::output(name);
  if (auto out = spin_->output(name, false)) return out;
  unknown_output(name, {"force_x", "force_y", "power_x", "power_y", "angle", "angular_velocity", "torque"});
}

std::vector<std::string> RotatingUnbalance::notes() const {
  if (spin_ && rpm_given_)
    return {"rpm is not used: the spin port is connected, the unbalance turns with that rotation"};
  return {};
}

ComponentInfo RotatingUnbalance::info() {
  ComponentInfo info;
  info.type = "RotatingUnbalance";
  info.summary =
      "Rotating mass unbalance in two lateral planes: (F_x, F_y) = m_e e Omega^2 (cos, sin)(Omega t + phase), "
      "Omega = 2 pi rpm / 60 (x -> y), effort sources at ports x and y; with the spin port connected Omega and the "
      "angle come from that rotation, which carries the reaction torque.";
  const double inf = 1e300;
  info.parameters = {
      {"mass", "kg", "unbalanced mass m_e", std::nullopt, 0, inf},
      {"eccentricity", "m", "radius e of the unbalanced mass", std::nullopt, 0, inf},
      {"rpm", "rev/min", "rotary speed; negative turns y -> x (required unless the spin port is connected)",
       std::nullopt, -inf, inf, false, false, true},
      {"phase", "rad", "angle of the unbalance from +x at t = 0", 0.0},
  };
  info.ports = {
      {"x", PortDomain::Lateral, PortEnd::SpringLike, "Se with F_x(t); <connect from=\"unb.x\" to=\"bha.p.x\"/>"},
      {"y", PortDomain::Lateral, PortEnd::SpringLike, "Se with F_y(t)"},
      {"spin", PortDomain::Rotational, PortEnd::SpringLike,
       "optional: 1-junction at the angular velocity Omega (x -> y positive) of the rotation carrying the mass; "
       "effort = the reaction torque m_e e Omega (x' cos + y' sin)(theta + phase). Connected, the forces use "
       "theta = integral of Omega and Omega^2: <connect from=\"pipe.bottom\" to=\"unb.spin\"/>"}};
  info.outputs = {{"force_x", "N", "F_x(t) (x connected)"},
                  {"force_y", "N", "F_y(t) (y connected)"},
                  {"power_x", "W", "power delivered into the point through x (x connected)"},
                  {"power_y", "W", "power delivered into the point through y (y connected)"},
                  {"angle", "rad", "the rotation angle theta, 0 at t = 0 (spin connected)"},
                  {"angular_velocity", "rad/s", "the angular velocity Omega of the rotation (spin connected)"},
                  {"torque", "N*m", "reaction torque the unbalance exerts against the rotation (spin connected)"}};
  info.example = {{{"mass", 2.0}, {"eccentricity", 0.05}, {"rpm", 120.0}}, {}};
  return info;
}

}  // namespace drillbond::components
