#pragma once
// MultiSpanBha: lateral vibration of a BHA of up to 4 tubular sections over up to 4 stabilizers
// (pinned supports), bit and top ends pinned / fixed / free, under the effective axial force of
// WOB and buoyed weight, in one or two lateral planes. The modes come from a Hermite finite-element
// eigen-analysis (components/beam_fe.h) and are exposed as a modal bond graph like ModalBeamSpan.
// See docs/components/MultiSpanBha.md.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "components/axial_lateral_coupling.h"
#include "components/beam_fe.h"
#include "components/component.h"
#include "components/modal_field_binding.h"
#include "components/mud_drag.h"

namespace drillbond::components {

class MultiSpanBha final : public Component {
 public:
  explicit MultiSpanBha(const ComponentArgs& args);

  static ComponentInfo info();
  PortRef port(const std::string& port) const override;
  void build(const BuildContext& ctx) override;
  std::shared_ptr<OutputFunction> output(const std::string& name) const override;
  std::optional<double> initial_displacement(const std::string& port, const BuildContext& ctx) const override;
  std::vector<std::string> notes() const override;
  std::vector<ReactionReport> reactions() const override;
  std::optional<double> port_position(const std::string& port) const override;

  std::size_t modes() const { return n_modes_; }
  std::size_t planes() const { return planes_; }
  const fe::BeamModes& beam() const { return beam_; }
  double length() const { return beam_.length(); }
  double frequency(std::size_t n) const { return beam_.frequency_hz(n - 1); }  // n = 1..modes [Hz]
  double modal_mass(std::size_t n) const { return m_[n - 1]; }
  double modal_stiffness(std::size_t n) const { return k_[n - 1]; }
  double modal_damping(std::size_t n) const { return c_[n - 1]; }
  double shape(std::size_t n, double s) const;  // phi_n(s), exact 0 at supports
  double participation() const { return beam_.participation_sum(n_modes_); }
  double axial_force(double s) const;  // N_eff used, tension positive

  // Element ids; plane 0 = x, 1 = y.
  std::string mode_junction(std::size_t plane, std::size_t n) const { return modal_junction_id(id(), plane, n); }
  std::string mass_element(std::size_t plane, std::size_t n) const { return mode_junction(plane, n) + ".mass"; }
  std::string stiffness_element(std::size_t plane, std::size_t n) const {
    return mode_junction(plane, n) + ".stiffness";
  }
  std::string damping_element(std::size_t plane, std::size_t n) const { return mode_junction(plane, n) + ".damping"; }
  // With torque != 0 (planes = 2) the 2 x modes one-port C's are replaced by one C-field over all
  // modal displacements (ports x1..xN, y1..yN) and the end-slope torque part by Se sources.
  bool torque_coupled() const { return coupled_; }
  std::string field_element() const { return modal_stiffness_field_id(id()); }
  // With axial DOFs (axial_segments > 0) the modal displacements are a C-field too: its stiffness is
  // the unloaded one, Phi^T K_E Phi (the axial load acts through the coupling field).
  const AxialLateralCoupling* axial() const { return axial_ ? &*axial_ : nullptr; }
  bool field_stiffness() const { return coupled_ || axial_.has_value(); }
  // The state holding modal displacement eta_n of a plane: (element, port).
  std::pair<std::string, std::size_t> displacement_state(std::size_t plane, std::size_t n) const {
    if (field_stiffness()) return {field_element(), plane * n_modes_ + n - 1};
    return {stiffness_element(plane, n), 0};
  }
  double torque() const { return torque_; }
  // Modal torque coupling: conservative W (antisymmetric) and end-slope S (symmetric), x-y block.
  const Eigen::MatrixXd& torque_conservative() const { return torque_w_; }
  const Eigen::MatrixXd& torque_end() const { return torque_s_; }

 private:
  struct Point {
    std::string name;
    double x = 0;
  };
  const Point* find_point(const std::string& name) const;
  std::vector<fe::BeamSection> sections_;
  std::vector<double> stabilizers_;
  fe::AxialForceProfile profile_;
  fe::BeamModes beam_;
  std::vector<Point> points_;
  std::size_t n_modes_ = 0, planes_ = 2;
  std::size_t initial_mode_ = 1;
  double eta0_ = 0, eta_dot0_y_ = 0;
  bool include_weight_ = true;
  double torque_ = 0;
  bool coupled_ = false;
  Eigen::MatrixXd torque_w_, torque_s_;
  std::vector<double> m_, k_, c_;
  std::shared_ptr<MudDragLaw> mud_drag_;  // components/mud_drag.h; null without drag
  Eigen::MatrixXd axial_geometric_;  // sum_k P_k G_k (one plane): the prestress's share of k_n, moved out of the C's
  std::optional<AxialLateralCoupling> axial_;
};

}  // namespace drillbond::components
