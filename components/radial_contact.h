#pragma once
// RadialContact: the wellbore wall around a point in two lateral planes. A 2-port C-field maps the
// point's displacement (x, y) to the radial contact force F = K pos(r - c)^e along (x, y)/r (Hertz
// point contact) or F = Johnson's line-contact law, an optional 2-port R-field adds Hunt-Crossley
// normal damping lambda F r', another Coulomb friction mu F against the sliding of the rotating
// collar on the wall. See docs/components/RadialContact.md.
#include <optional>
#include <string>
#include <vector>

#include "components/component.h"
#include "components/line_contact.h"

namespace drillbond::components {

// C-field law: q = (x, y) -> e = F(r) (x/r, y/r), F = K pos(r - c)^e. Event g = r - c.
class RadialContactLaw final : public Law {
 public:
  RadialContactLaw(double clearance, double stiffness, double exponent);
  // Johnson line contact instead of K delta^e.
  RadialContactLaw(double clearance, const JohnsonLineContact& line);
  void evaluate(const double* in, double* out, const LawContext& ctx) const override;
  double stored_energy(const double* in, const LawContext& ctx) const override;  // K/(e+1) delta^(e+1)
  std::size_t event_count() const override { return 1; }
  void event_functions(const double* in, double* g, const LawContext& ctx) const override;
  std::string describe(const std::vector<std::string>& input_names) const override;
  double force(double r) const;  // K pos(r - c)^e, or the line law of pos(r - c)

 private:
  double c_, K_, e_;
  std::optional<JohnsonLineContact> line_;
};

// R-field law, resistance form: f = (x', y') -> e = F_d (x, y)/r, the Hunt-Crossley normal damping
// F_d = lambda F(r) r' (r' = (x x' + y y')/r), limited so that F + F_d >= 0 (the wall never pulls).
// Reads (x, y) from the C-field's states.
class RadialDamperLaw final : public Law {
 public:
  RadialDamperLaw(std::string field_id, RadialContactLaw normal, double lambda);
  void evaluate(const double* in, double* out, const LawContext& ctx) const override;
  LawPtr bind(const StateResolver& states) const override;
  bool depends_on_state() const override { return true; }
  std::string describe(const std::vector<std::string>& input_names) const override;
  double damping_force(double x, double y, double vx, double vy) const;  // F_d (clamped), along (x, y)/r

 private:
  std::string field_;
  std::size_t ix_ = 0, iy_ = 0;
  RadialContactLaw normal_;
  double lambda_;
};

// R-field law, resistance form: f = (x', y') -> e = mu F tanh(v_t / v_reg) t, t = (-y, x)/r the
// tangential unit vector, v_t = r_collar Omega + (x y' - y x')/r the sliding velocity of the collar
// surface against the wall (rotation about +z, x -> y positive). e is the force the string exerts
// on the wall; the wall's friction on the string is -e. Reads (x, y) from the C-field's states.
// With `spin_port` the law has a third port whose flow is the collar's angular velocity Omega (used
// instead of the constant `omega`) and whose effort is the friction torque mu F tanh(v_t / v_reg) r_c
// the collar exerts on the wall: the power in, mu F tanh(v_t / v_reg) v_t, is then >= 0.
class RadialFrictionLaw final : public Law {
 public:
  RadialFrictionLaw(std::string field_id, double clearance, double stiffness, double exponent, double mu,
                    double collar_radius, double omega, double v_reg);
  RadialFrictionLaw(std::string field_id, RadialContactLaw normal, double mu, double collar_radius, double omega,
                    double v_reg, bool spin_port = false);
  void evaluate(const double* in, double* out, const LawContext& ctx) const override;
  LawPtr bind(const StateResolver& states) const override;
  bool depends_on_state() const override { return true; }
  std::string describe(const std::vector<std::string>& input_names) const override;
  // (e_x, e_y) at displacement (x, y) and velocity (vx, vy), the collar turning at the constant omega.
  void force(double x, double y, double vx, double vy, double out[2]) const {
    force_and_torque(x, y, vx, vy, omega_, out);
  }
  // (e_x, e_y) with the collar turning at `omega`; returns the friction torque mu F tanh(v_t / v_reg) r_c.
  double force_and_torque(double x, double y, double vx, double vy, double omega, double out[2]) const;

 private:
  std::string field_;
  std::size_t ix_ = 0, iy_ = 0;
  RadialContactLaw normal_;
  double mu_, rc_, omega_, vreg_;
  bool spin_;
};

class RadialContact final : public Component {
 public:
  explicit RadialContact(const ComponentArgs& args);
  static ComponentInfo info();
  PortRef port(const std::string& port) const override;
  void build(const BuildContext& ctx) override;
  std::shared_ptr<OutputFunction> output(const std::string& name) const override;
  std::vector<std::string> notes() const override;
  std::vector<ReactionReport> reactions() const override;

  std::string field_element() const { return id() + ".wall"; }
  std::string friction_element() const { return id() + ".friction"; }
  std::string damper_element() const { return id() + ".damper"; }
  std::string spin_junction() const { return id() + ".spin"; }  // 1: the collar's angular velocity
  const RadialContactLaw& normal_law() const { return normal_; }

 private:
  double c_, K_, e_, mu_, rc_, omega_, vreg_, lambda_;
  RadialContactLaw normal_;
  bool line_ = false;
  bool spin_connected_ = false;  // set by build: the friction reads Omega from the spin port
  double x0_ = 0, y0_ = 0;       // the point's initial displacement (set by build)
};

}  // namespace drillbond::components
