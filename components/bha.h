#pragma once
// Bha: a bottom-hole assembly written as a tool list from the bit up (<bit>, then any sequence of
// <section>, <stabilizer> and <mass>, then <top>), meshed with Hermite beam elements of a target
// length (components/beam_fe.h), in one or two lateral planes, under WOB, buoyed weight and the
// lateral weight component of an inclined hole. Stabilizers are ideal pins or contacts with the
// hole wall (gauge clearance (hole - blade) / 2). The lowest `modes` modes become a modal bond
// graph like MultiSpanBha's; the layout and its FE model also feed the BHA analyses
// (components/bha_analysis.h: paired modes, forced response, static contact solve).
// See docs/components/Bha.md.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "components/axial_lateral_coupling.h"
#include "components/beam_fe.h"
#include "components/component.h"
#include "components/modal_field_binding.h"
#include "components/mud_drag.h"

namespace drillbond::components {

// The tool list, positions from the bit [m], SI throughout.
struct BhaLayout {
  struct Section {
    std::string name;
    double bottom = 0, length = 0;
    double outer_diameter = 0, inner_diameter = 0, youngs_modulus = 0, density = 0;
    double connection_mass = 0;  // lumped at the section's top [kg]
    double unbalance = 0;        // m e at mid-length [kg m]
    fe::BeamSection beam;        // EI, mu (steel + added + internal mud), A
    double top() const { return bottom + length; }
  };
  struct Stabilizer {
    std::string name;
    double position = 0, blade_diameter = 0;
    bool pinned = true;
    double clearance = 0;     // (hole - blade) / 2 [m]; < 0 is over gauge (preloaded)
    double blade_length = 0;  // 0: a point support; else the blade spans position +- blade_length / 2
    double friction = 0;      // Coulomb coefficient of the blades on the wall (contact stabilizers)
    // Where it touches: {position}, or the blade's two ends {bottom, top}, named "<name>" or
    // "<name>.bottom", "<name>.top".
    std::vector<std::pair<std::string, double>> contacts() const {
      if (blade_length <= 0) return {{name, position}};
      return {{name + ".bottom", position - 0.5 * blade_length}, {name + ".top", position + 0.5 * blade_length}};
    }
  };
  struct Mass {
    std::string name;
    double position = 0, mass = 0, rotary_inertia = 0, unbalance = 0;
  };
  std::vector<Section> sections;
  std::vector<Stabilizer> stabilizers;
  std::vector<Mass> masses;
  fe::EndCondition bit = fe::EndCondition::Pinned, top = fe::EndCondition::Pinned;
  double bit_diameter = 0, hole_diameter = 0;
  double length() const { return sections.empty() ? 0.0 : sections.back().top(); }
  // The section at s (the upper one at a boundary), for EI and OD along the BHA.
  const Section& section_at(double s) const;
  // Radial clearance of the body to the wall at s: (hole - OD(s)) / 2.
  double wall_clearance(double s) const { return 0.5 * (hole_diameter - section_at(s).outer_diameter); }
};

struct BhaLoads {
  double wob = 0;          // [N]
  double mud_density = 0;  // [kg/m^3]
  double inclination = 0;  // [rad] from vertical
  bool include_weight = true;
};

class Bha final : public Component {
 public:
  explicit Bha(const ComponentArgs& args);

  static ComponentInfo info();
  PortRef port(const std::string& port) const override;
  void build(const BuildContext& ctx) override;
  std::shared_ptr<OutputFunction> output(const std::string& name) const override;
  std::optional<double> initial_displacement(const std::string& port, const BuildContext& ctx) const override;
  // x of a point's port [m from the bit]: the position `drillbond static` gives a contact on it.
  std::optional<double> port_position(const std::string& port) const override;
  std::vector<std::string> notes() const override;
  // The static solution in the inclined hole (bha_static, components/bha_analysis.h): one row per
  // support or contact (bit, each stabilizer, the top, each wall-contact region), for `drillbond static`.
  std::vector<ReactionReport> reactions() const override;

  const BhaLayout& layout() const { return layout_; }
  const BhaLoads& loads() const { return loads_; }
  // The FE model the modes come from (sections, pinned stabilizers, lumped masses, ends, mesh);
  // its axial force is axial_force() below, already in beam()'s stiffness matrix.
  const fe::BeamModel& beam_model() const { return model_; }
  const fe::BeamModes& beam() const { return beam_; }
  std::size_t modes() const { return n_modes_; }
  std::size_t planes() const { return planes_; }
  double damping_ratio() const { return zeta_; }
  double frequency(std::size_t n) const { return beam_.frequency_hz(n - 1); }  // [Hz], n from 1
  // Effective axial force N_eff(s), tension positive: -WOB + buoyed weight cos(inclination) s.
  double axial_force(double s) const;
  // Lateral buoyed weight per length toward the low side, w_b sin(inclination) [N/m].
  double lateral_weight(double s) const;
  double buoyed_weight_per_length(double s) const;
  double bit_force() const { return bit_force_; }
  double bit_force_order() const { return bit_force_order_; }

  std::string mode_junction(std::size_t plane, std::size_t n) const { return modal_junction_id(id(), plane, n); }
  std::string mass_element(std::size_t plane, std::size_t n) const { return mode_junction(plane, n) + ".mass"; }
  std::string stiffness_element(std::size_t plane, std::size_t n) const {
    return mode_junction(plane, n) + ".stiffness";
  }
  std::string contact_element(const std::string& stabilizer) const { return id() + "." + stabilizer + ".wall"; }
  std::string friction_element(const std::string& contact) const { return id() + "." + contact + ".friction"; }
  double rotary_speed() const { return omega_; }  // [rad/s], counter-clockwise from +x to +y
  // Optional rotational port: the blades' friction slides at the flow of this 1-junction instead of the
  // constant rpm and its torque loads the rotation connected there (as RadialContact's spin port).
  std::string spin_junction() const { return id() + ".spin"; }
  // With torque != 0 (planes = 2) the one-port C's become one C-field over both planes' modal
  // displacements and the end-slope torque part Se sources, as MultiSpanBha (components/modal_torque.h).
  double torque() const { return torque_; }
  bool torque_coupled() const { return torque_w_.size() > 0; }
  std::string field_element() const { return modal_stiffness_field_id(id()); }
  // With axial DOFs (axial_segments > 0, components/axial_lateral_coupling.h) the modal displacements
  // are a C-field too, as MultiSpanBha's: the axial load acts through the coupling field.
  const AxialLateralCoupling* axial() const { return axial_ ? &*axial_ : nullptr; }
  bool field_stiffness() const { return torque_coupled() || axial_.has_value(); }
  // The state holding modal displacement eta_n (n from 1) of a plane: (element, port).
  std::pair<std::string, std::size_t> displacement_state(std::size_t plane, std::size_t n) const {
    if (field_stiffness()) return {field_element(), plane * n_modes_ + n - 1};
    return {stiffness_element(plane, n), 0};
  }

 private:
  struct Point {
    std::string name;
    double x = 0;
    bool used[2] = {false, false};
    bool internal = false;  // a contact stabilizer's own point (its wall contact is built inside)
  };
  const Point* find_point(const std::string& name) const;
  const BhaLayout::Stabilizer* find_stabilizer(const std::string& name) const;
  // Does a stabilizer have the output <name>.friction_force / .friction_torque (by structure, not by its friction)?
  bool blade_friction_output(const BhaLayout::Stabilizer* st, const std::string& output) const;
  double shape(std::size_t n, double s) const;

  BhaLayout layout_;
  BhaLoads loads_;
  fe::BeamModel model_;
  fe::BeamModes beam_;
  std::vector<Point> points_;
  std::size_t n_modes_ = 0, planes_ = 2;
  double zeta_ = 0, contact_stiffness_ = 0, contact_exponent_ = 1;
  double omega_ = 0, friction_velocity_ = 1e-3;  // blade friction: rotary speed, tanh regularisation
  bool spin_connected_ = false;                  // set by build: the blade friction reads Omega at spin
  double bit_force_ = 0, bit_force_order_ = 1;
  double torque_ = 0;
  Eigen::MatrixXd torque_w_, torque_s_;  // modal torque coupling W_m, S_m (empty without torque)
  std::size_t initial_mode_ = 1;
  double eta0_ = 0, eta_dot0_y_ = 0;  // initial modal displacement (x) and velocity (y) of initial_mode_
  std::vector<double> m_, k_, c_;
  std::shared_ptr<MudDragLaw> mud_drag_;  // null without drag
  Eigen::MatrixXd axial_geometric_;       // sum_k P_k G_k (one plane): the prestress's share, moved out of the C's
  std::optional<AxialLateralCoupling> axial_;
};

}  // namespace drillbond::components
