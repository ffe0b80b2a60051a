#include "components/radial_contact.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace drillbond::components {

RadialContactLaw::RadialContactLaw(double c, double K, double e) : Law(2, 2), c_(c), K_(K), e_(e) {}

RadialContactLaw::RadialContactLaw(double c, const JohnsonLineContact& line)
    : Law(2, 2), c_(c), K_(0), e_(1), line_(line) {}

double RadialContactLaw::force(double r) const {
  const double d = r - c_;
  if (d <= 0) return 0.0;
  if (line_) return line_->force(d);
  return e_ == 1.0 ? K_ * d : K_ * std::pow(d, e_);
}

void RadialContactLaw::evaluate(const double* in, double* out, const LawContext&) const {
  const double r = std::hypot(in[0], in[1]);
  const double F = force(r);
  if (F == 0.0) {
    out[0] = out[1] = 0.0;
    return;
  }
  out[0] = F * in[0] / r;
  out[1] = F * in[1] / r;
}

double RadialContactLaw::stored_energy(const double* in, const LawContext&) const {
  const double d = std::hypot(in[0], in[1]) - c_;
  if (!(d > 0)) return 0.0;
  if (line_) return line_->energy(d);
  return K_ / (e_ + 1.0) * std::pow(d, e_ + 1.0);
}

void RadialContactLaw::event_functions(const double* in, double* g, const LawContext&) const {
  g[0] = std::hypot(in[0], in[1]) - c_;
}

std::string RadialContactLaw::describe(const std::vector<std::string>& n) const {
  const std::string x = n.size() > 0 ? n[0] : "x", y = n.size() > 1 ? n[1] : "y";
  const std::string r = "hypot(" + x + ", " + y + ")";
  if (line_)
    return "F_Johnson(pos(" + r + " - " + format_number(c_) + ")) * (" + x + ", " + y + ") / " + r +
           ", delta = F/S (ln(4 S dR / F) - 1), S = pi L E*";
  return format_number(K_) + " * pos(" + r + " - " + format_number(c_) + ")^" + format_number(e_) + " * (" + x + ", " +
         y + ") / " + r;
}

RadialFrictionLaw::RadialFrictionLaw(std::string field_id, double c, double K, double e, double mu, double rc,
                                     double omega, double v_reg)
    : RadialFrictionLaw(std::move(field_id), RadialContactLaw(c, K, e), mu, rc, omega, v_reg) {}

RadialFrictionLaw::RadialFrictionLaw(std::string field_id, RadialContactLaw normal, double mu, double rc, double omega,
                                     double v_reg, bool spin_port)
    : Law(spin_port ? 3 : 2, spin_port ? 3 : 2),
      field_(std::move(field_id)),
      normal_(std::move(normal)),
      mu_(mu),
      rc_(rc),
      omega_(omega),
      vreg_(v_reg),
      spin_(spin_port) {}

LawPtr RadialFrictionLaw::bind(const StateResolver& states) const {
  const auto x = states.find_state(field_ + ".state1"), y = states.find_state(field_ + ".state2");
  if (!x || !y) throw std::invalid_argument("friction law cannot find the states of C-field '" + field_ + "'");
  auto bound = std::make_shared<RadialFrictionLaw>(*this);
  bound->ix_ = *x;
  bound->iy_ = *y;
  return bound;
}

double RadialFrictionLaw::force_and_torque(double x, double y, double vx, double vy, double omega,
                                           double out[2]) const {
  const double r = std::hypot(x, y), F = normal_.force(r);
  if (F == 0.0) {
    out[0] = out[1] = 0.0;
    return 0.0;
  }
  const double tx = -y / r, ty = x / r;
  const double vt = rc_ * omega + vx * tx + vy * ty;
  const double Ft = mu_ * F * std::tanh(vt / vreg_);
  out[0] = Ft * tx;
  out[1] = Ft * ty;
  return Ft * rc_;
}

void RadialFrictionLaw::evaluate(const double* in, double* out, const LawContext& ctx) const {
  if (spin_) out[2] = force_and_torque(ctx.x[ix_], ctx.x[iy_], in[0], in[1], in[2], out);
  else force(ctx.x[ix_], ctx.x[iy_], in[0], in[1], out);
}

std::string RadialFrictionLaw::describe(const std::vector<std::string>& n) const {
  const std::string fx = n.size() > 0 ? n[0] : "f1", fy = n.size() > 1 ? n[1] : "f2";
  if (spin_) {
    const std::string w = n.size() > 2 ? n[2] : "f3";
    return format_number(mu_) + " * F_n(" + field_ + ") * tanh((" + format_number(rc_) + " * " + w + " + t.(" + fx +
           ", " + fy + ")) / " + format_number(vreg_) + ") * (t, " + format_number(rc_) + "), t = (-y, x)/r";
  }
  return format_number(mu_) + " * F_n(" + field_ + ") * tanh((" + format_number(rc_ * omega_) + " + t.(" + fx + ", " +
         fy + ")) / " + format_number(vreg_) + ") * t, t = (-y, x)/r";
}

RadialDamperLaw::RadialDamperLaw(std::string field_id, RadialContactLaw normal, double lambda)
    : Law(2, 2), field_(std::move(field_id)), normal_(std::move(normal)), lambda_(lambda) {}

LawPtr RadialDamperLaw::bind(const StateResolver& states) const {
  const auto x = states.find_state(field_ + ".state1"), y = states.find_state(field_ + ".state2");
  if (!x || !y) throw std::invalid_argument("contact damping law cannot find the states of C-field '" + field_ + "'");
  auto bound = std::make_shared<RadialDamperLaw>(*this);
  bound->ix_ = *x;
  bound->iy_ = *y;
  return bound;
}

double RadialDamperLaw::damping_force(double x, double y, double vx, double vy) const {
  const double r = std::hypot(x, y), F = normal_.force(r);
  if (F == 0.0) return 0.0;
  const double Fd = lambda_ * F * (x * vx + y * vy) / r;
  return Fd > -F ? Fd : -F;  // never pull
}

void RadialDamperLaw::evaluate(const double* in, double* out, const LawContext& ctx) const {
  const double x = ctx.x[ix_], y = ctx.x[iy_];
  const double Fd = damping_force(x, y, in[0], in[1]);
  if (Fd == 0.0) {
    out[0] = out[1] = 0.0;
    return;
  }
  const double r = std::hypot(x, y);
  out[0] = Fd * x / r;
  out[1] = Fd * y / r;
}

std::string RadialDamperLaw::describe(const std::vector<std::string>& n) const {
  const std::string fx = n.size() > 0 ? n[0] : "f1", fy = n.size() > 1 ? n[1] : "f2";
  return "max(" + format_number(lambda_) + " * F_n(" + field_ + ") * r', -F_n) * (x, y)/r, r' = (x " + fx + " + y " +
         fy + ")/r";
}

namespace {

RadialContactLaw radial_normal_law(const ComponentArgs& a) {
  const double c = a.get("clearance");
  if (a.get("law") == 1.0) {
    const double L = a.get("contact_length"), E = a.get("youngs_modulus"), nu = a.get("poisson_ratio");
    if (!(L > 0))
      throw ModelError(a.where, "component '" + a.id + "': law = 1 (Johnson line contact) needs contact_length > 0");
    // Two steel bodies of the same E, nu: 1/E* = 2 (1 - nu^2) / E.
    return RadialContactLaw(c, JohnsonLineContact(L, E / (2.0 * (1.0 - nu * nu)), c));
  }
  if (!(a.get("stiffness") > 0))
    throw ModelError(a.where, "component '" + a.id +
                                  "': 'stiffness' must be > 0 for the Hertz point law (law = 0); it is missing or 0");
  return RadialContactLaw(c, a.get("stiffness"), a.get("exponent"));
}

// Normal force seen by the wall: elastic F(r) plus the clamped Hunt-Crossley part, from the field's
// states and port flows.
class RadialNormalForceOutput final : public OutputFunction {
 public:
  RadialNormalForceOutput(std::string field, RadialContactLaw normal, double lambda)
      : field_(std::move(field)), damper_(field_, normal, lambda), normal_(std::move(normal)), lambda_(lambda) {}
  void bind(const ModelLayout& l) override {
    ix_ = l.state_index(field_, 0);
    iy_ = l.state_index(field_, 1);
    if (lambda_ > 0) {
      fx_ = l.flow_slot(field_, 0);
      fy_ = l.flow_slot(field_, 1);
    }
  }
  double value(const RunView& r) const override {
    const double x = r.x[ix_], y = r.x[iy_];
    double F = normal_.force(std::hypot(x, y));
    // The C-field's port flow is the rate of its state whichever way its bond points.
    if (lambda_ > 0 && F > 0) F += damper_.damping_force(x, y, r.vars[fx_], r.vars[fy_]);
    return F;
  }

 private:
  std::string field_;
  RadialDamperLaw damper_;
  RadialContactLaw normal_;
  double lambda_;
  std::size_t ix_ = 0, iy_ = 0, fx_ = 0, fy_ = 0;
};

}  // namespace

RadialContact::RadialContact(const ComponentArgs& a)
    : Component(a),
      c_(a.get("clearance")),
      K_(a.get("stiffness")),
      e_(a.get("exponent")),
      mu_(a.get("friction")),
      rc_(a.get("collar_radius")),
      omega_(a.get("rpm") * 2.0 * std::numbers::pi / 60.0),
      vreg_(a.get("friction_velocity")),
      lambda_(a.get("damping")),
      normal_(radial_normal_law(a)),
      line_(a.get("law") == 1.0) {}

PortRef RadialContact::port(const std::string& port) const {
  if (port != "x" && port != "y" && port != "spin") unknown_port(port, {"x", "y", "spin"});
  return PortRef{id() + "." + port, port};
}

void RadialContact::build(const BuildContext& ctx) {
  if (!ctx.connected("x") || !ctx.connected("y"))
    fail(std::string("port '") + (ctx.connected("x") ? "y" : "x") +
         "' is not connected; connect both planes of a point: <connect from=\"bha.p.x\" to=\"" + id() +
         ".x\"/> and from=\"bha.p.y\" to=\"" + id() + ".y\"");
  x0_ = ctx.peer_initial_displacement("x").value_or(0.0);
  y0_ = ctx.peer_initial_displacement("y").value_or(0.0);
  BondGraph& g = ctx.graph();
  const auto element = [&](const std::string& eid, ElementKind kind, LawPtr law, std::vector<double> x0) {
    Element e = make_element(eid, kind, id(), where(), std::move(law));
    e.initial_state = std::move(x0);
    g.add_element(std::move(e));
  };
  element(id() + ".x", ElementKind::One, nullptr, {});
  element(id() + ".y", ElementKind::One, nullptr, {});
  spin_connected_ = ctx.connected("spin");
  if (spin_connected_) {
    element(spin_junction(), ElementKind::One, nullptr, {});
    // Without friction nothing loads the rotation: a zero-torque R keeps the junction joined.
    if (!(mu_ > 0)) {
      element(spin_junction() + ".free", ElementKind::R, std::make_shared<LinearLaw>(0.0), {});
      g.add_bond(spin_junction(), spin_junction() + ".free", where());
    }
  }
  element(field_element(), ElementKind::CField, std::make_shared<RadialContactLaw>(normal_), {x0_, y0_});
  g.add_bond(id() + ".x", field_element(), where());
  g.add_bond(id() + ".y", field_element(), where());
  if (lambda_ > 0) {
    element(damper_element(), ElementKind::RField, std::make_shared<RadialDamperLaw>(field_element(), normal_, lambda_),
            {});
    g.add_bond(id() + ".x", damper_element(), where());
    g.add_bond(id() + ".y", damper_element(), where());
  }
  if (mu_ > 0) {
    element(friction_element(), ElementKind::RField,
            std::make_shared<RadialFrictionLaw>(field_element(), normal_, mu_, rc_, omega_, vreg_, spin_connected_),
            {});
    g.add_bond(id() + ".x", friction_element(), where());
    g.add_bond(id() + ".y", friction_element(), where());
    // Third port: the friction torque loads the rotation the spin port connects to.
    if (spin_connected_) g.add_bond(spin_junction(), friction_element(), where());
  }
}

std::shared_ptr<OutputFunction> RadialContact::output(const std::string& name) const {
  const double c = c_;
  const RadialContactLaw law = normal_;
  const auto fn = [&](StateFunctionOutput::Fn f) {
    // The field's two states: state_index(field, port).
    class FieldOutput final : public OutputFunction {
     public:
      FieldOutput(std::string el, StateFunctionOutput::Fn f) : el_(std::move(el)), f_(std::move(f)) {}
      void bind(const ModelLayout& l) override {
        i_ = l.state_index(el_, 0);
        j_ = l.state_index(el_, 1);
      }
      double value(const RunView& r) const override {
        buf_[0] = r.x[i_];
        buf_[1] = r.x[j_];
        return f_(r.t, buf_);
      }

     private:
      std::string el_;
      StateFunctionOutput::Fn f_;
      std::size_t i_ = 0, j_ = 0;
      mutable std::vector<double> buf_ = std::vector<double>(2);
    };
    return std::make_shared<FieldOutput>(field_element(), std::move(f));
  };
  if (name == "radial_deflection")
    return fn([](double, const std::vector<double>& s) { return std::hypot(s[0], s[1]); });
  if (name == "penetration")
    return fn([c](double, const std::vector<double>& s) { return std::max(0.0, std::hypot(s[0], s[1]) - c); });
  if (name == "force") return std::make_shared<RadialNormalForceOutput>(field_element(), normal_, lambda_);
  if (name == "elastic_force")
    return fn([law](double, const std::vector<double>& s) { return law.force(std::hypot(s[0], s[1])); });
  if (name == "in_contact")
    return fn([c](double, const std::vector<double>& s) { return std::hypot(s[0], s[1]) > c ? 1.0 : 0.0; });
  if (name == "orbit_angle") return fn([](double, const std::vector<double>& s) { return std::atan2(s[1], s[0]); });
  if (name == "force_x")
    return std::make_shared<BondVariableOutput>(field_element(), BondVariableOutput::Which::Effort, 1.0, 0);
  if (name == "force_y")
    return std::make_shared<BondVariableOutput>(field_element(), BondVariableOutput::Which::Effort, 1.0, 1);
  // The friction outputs exist whatever the friction's value (a sweep may start at 0): without friction
  // there is no friction field and they read 0.
  if (mu_ == 0 && (name == "friction_power" || (name == "friction_torque" && spin_connected_)))
    return std::make_shared<ConstantOutput>(0.0);
  if (name == "friction_power") {
    // Power into the friction R-field over all its ports: with the spin port connected the whole
    // dissipation mu F tanh(v_t / v_reg) v_t >= 0; at a constant rpm the lateral part alone.
    class P final : public OutputFunction {
     public:
      P(std::string el, std::size_t ports) : el_(std::move(el)), n_(ports) {}
      void bind(const ModelLayout& l) override {
        for (std::size_t k = 0; k < n_; ++k) {
          e_[k] = l.effort_slot(el_, k);
          f_[k] = l.flow_slot(el_, k);
          s_[k] = l.inward_sign(el_, k);
        }
      }
      double value(const RunView& r) const override {
        double p = 0;
        for (std::size_t k = 0; k < n_; ++k) p += s_[k] * r.vars[e_[k]] * r.vars[f_[k]];
        return p;
      }

     private:
      std::string el_;
      std::size_t n_;
      std::size_t e_[3] = {0, 0, 0}, f_[3] = {0, 0, 0};
      double s_[3] = {1, 1, 1};
    };
    return std::make_shared<P>(friction_element(), spin_connected_ ? 3 : 2);
  }
  if (name == "friction_torque" && spin_connected_)
    return std::make_shared<BondVariableOutput>(friction_element(), BondVariableOutput::Which::Effort, 1.0, 2);
  if (name == "angular_velocity" && spin_connected_)
    return std::make_shared<BondVariableOutput>(spin_junction(), BondVariableOutput::Which::Flow);
  unknown_output(
      name, {"radial_deflection", "penetration", "force", "elastic_force", "in_contact", "orbit_angle", "force_x",
             "force_y", "friction_power", "friction_torque (spin connected)", "angular_velocity (spin connected)"});
}

std::vector<std::string> RadialContact::notes() const {
  std::vector<std::string> out;
  const double r0 = std::hypot(x0_, y0_);
  if (r0 > c_)
    out.push_back("starts in contact: initial radial deflection " + format_number(r0) + " m exceeds the clearance " +
                  format_number(c_) + " m");
  if (mu_ > 0 && omega_ != 0 && rc_ == 0)
    out.push_back("friction with rpm != 0 but collar_radius = 0: the collar's surface speed is ignored");
  if (spin_connected_ && omega_ != 0)
    out.push_back("rpm = " + format_number(omega_ * 30.0 / kPi) +
                  " is not used: the spin port is connected, the friction reads the collar's angular velocity there");
  if (spin_connected_ && !(mu_ > 0 && rc_ > 0))
    out.push_back("the spin port is connected but friction or collar_radius is 0: no torque reaches the rotation");
  return out;
}

std::vector<ReactionReport> RadialContact::reactions() const {
  return {{id(), std::nullopt, "x", output("force"), nullptr, output("penetration"), ""}};
}

ComponentInfo RadialContact::info() {
  ComponentInfo info;
  info.type = "RadialContact";
  info.summary =
      "Wellbore wall around a point in two lateral planes: radial force F = K pos(r - c)^e (Hertz point) or Johnson's "
      "line-contact law along (x, y)/r (a 2-port C-field), optional Hunt-Crossley normal damping and Coulomb friction "
      "mu F against the rotating collar surface (2-port R-fields); the optional spin port takes the collar's angular "
      "velocity from a rotation and loads it with the friction torque.";
  const double inf = 1e300;
  info.parameters = {
      {"clearance", "m", "radial clearance c = (D_hole - D_o)/2", std::nullopt, 0, inf, true},
      {"law", "1", "normal contact law: 0 = Hertz point contact K pos(r - c)^e, 1 = Johnson line contact", 0.0, 0, 1,
       false, true},
      {"stiffness", "N/m^e", "law 0: contact stiffness K (required for law 0)", 0.0, 0, inf},
      {"exponent", "1", "law 0: force exponent e (1.5 Hertz, 1 linear)", 1.5, 1, 3},
      {"contact_length", "m", "law 1: length L of the line contact (stabilizer blade / collar length on the wall)", 0.0,
       0, inf},
      {"youngs_modulus", "Pa", "law 1: Young's modulus E of string and wall (both steel/rock of the same E)", 207e9, 0,
       inf, true},
      {"poisson_ratio", "1", "law 1: Poisson ratio nu (E* = E / (2 (1 - nu^2)))", 0.3, 0, 0.5},
      {"damping", "s/m", "Hunt-Crossley normal damping lambda: F_d = lambda F r' while in contact, never pulling", 0.0,
       0, inf},
      {"friction", "1", "Coulomb friction coefficient mu (0 = none)", 0.0, 0, 2},
      {"collar_radius", "m", "collar outer radius r_c (surface speed r_c Omega)", 0.0, 0, inf},
      {"rpm", "rev/min",
       "rotary speed of the collar, counter-clockwise from +x to +y (not used when the spin port is connected)", 0.0},
      {"friction_velocity", "m/s", "regularisation: tanh(v_t / v_reg) replaces sign(v_t)", 1e-3, 0, inf, true},
  };
  info.ports = {{"x", PortDomain::Lateral, PortEnd::SpringLike,
                 "1-junction at the point's x velocity; effort = x force exerted by the string on the wall. "
                 "<connect from=\"bha.p.x\" to=\"wall.x\"/>"},
                {"y", PortDomain::Lateral, PortEnd::SpringLike, "same for y (a wall acts on one point)"},
                {"spin", PortDomain::Rotational, PortEnd::SpringLike,
                 "optional: 1-junction at the collar's angular velocity Omega (x -> y positive, the drilling "
                 "direction); effort = friction torque mu F tanh(v_t / v_reg) r_c the collar exerts on the wall. "
                 "Connected, the friction slides at v_t = r_c Omega + t.(x', y') and its torque loads the rotation: "
                 "<connect from=\"pipe.bottom\" to=\"wall.spin\"/>"}};
  info.outputs = {
      {"radial_deflection", "m", "r = sqrt(x^2 + y^2) seen by the wall"},
      {"penetration", "m", "pos(r - c)"},
      {"force", "N", "normal force on the wall: elastic F(r) plus the Hunt-Crossley part (>= 0)"},
      {"elastic_force", "N", "elastic part F(r): K pos(r - c)^e, or Johnson's line law"},
      {"in_contact", "1", "1 while r > c"},
      {"orbit_angle", "rad", "atan2(y, x)"},
      {"force_x", "N", "x component of the normal force on the wall"},
      {"force_y", "N", "y component"},
      {"friction_power", "W",
       "power into the friction R-field (at a constant rpm negative when the rotating collar drives whirl; with the "
       "spin port connected the whole dissipation F_t v_t >= 0); 0 without friction"},
      {"friction_torque", "N*m",
       "torque mu F tanh(v_t / v_reg) r_c of the wall's friction against the rotation, 0 without friction (spin "
       "connected)"},
      {"angular_velocity", "rad/s", "the collar's angular velocity Omega (spin connected)"},
  };
  info.example = {{{"clearance", 0.02}, {"stiffness", 1e8}, {"friction", 0.3}, {"collar_radius", 0.1}, {"rpm", 60.0}},
                  {}};
  return info;
}

}  // namespace drillbond::components
