#pragma once
// Axial degrees of freedom of a lateral beam component (ModalBeamSpan, MultiSpanBha, Bha) and their
// energy-consistent coupling with its lateral modes (geometric nonlinearity, axial stiffening).
//
// The beam's axis is lumped like AxialRod: N segments, N + 1 nodes j = 0 (top) .. N (bottom), node
// masses by tributary length, one spring per segment, velocities downward and forces compression
// positive. Lateral deflection shortens the chord of segment k by s_k = 1/2 eta^T G_k eta (G_k =
// int over the segment of phi_n' phi_m' ds), so the spring of segment k stores 1/2 k_k q_k^2 with
//   q_k = chord compression - s_k(eta),    q_k' = v_(k-1) - v_k - sum_n (G_k eta)_n eta_n'.
// The last term is one state-modulated transformer (MTF, ratio r_kn = -(G_k eta)_n) per segment and
// lateral coordinate between the coordinate's 1-junction and the segment's 0-junction; the same MTF
// puts the effort N_k (G_k eta)_n on the lateral mode, i.e. the geometric stiffness of the current
// axial force. The MTFs conserve power, so the energy audit closes with nothing supplied by the
// coupling. See docs/bond-graph-conventions.md, "Axial-lateral coupling field".
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "components/beam_fe.h"
#include "components/component.h"

namespace drillbond::components {

// A lateral modal coordinate the axial chain couples to: its 1-junction (flow eta_n') and the state
// holding eta_n, named as the compiler's StateResolver knows it ("<C>.state" or "<field>.state<k>").
struct LateralCoordinate {
  std::string label;           // for element ids: "mode3", "x.mode3"
  std::string junction;        // 1-junction of the coordinate
  std::string state_element;   // the C (or C-field) holding eta_n ...
  std::size_t state_port = 0;  // ... at this port
  bool field = false;          // state_element is a C-field
  double initial = 0;          // eta_n(0)
};

struct AxialChainSpec {
  std::vector<double> segment_length;     // h_k, k = 1..N from the top [m]
  std::vector<double> segment_stiffness;  // E A / h_k [N/m]
  std::vector<double> segment_mass;       // rho A h_k [kg] (half to each end node)
  // Steel volume A h_k of each segment [m^3]: the buoyancy and the pressure force of `drillbond static`'s
  // axial profile (the chain itself carries no weight: it works about the static state). Empty: unknown.
  std::vector<double> segment_volume;
  double damping_per_length = 0;  // viscous damping to ground per length [N s/m^2]
  // Static compression of each segment at t = 0 (the load the lateral modes are built at) [N].
  std::vector<double> prestress;
  // Port types fixed by top_end / bottom_end (true = spring type); unset: resolved from the connection.
  std::optional<bool> top_spring, bottom_spring;
  // Constant downward force on node j = 0..N (buoyed weight that balances a prestress varying along the
  // chain), an Se per non-zero entry; empty = none.
  std::vector<double> node_load;
  // The end nodes hold the end segments' prestress themselves (an Se of P_1 down on the top node and of
  // P_N up on the bottom node), so the parts at the ends pass only the force change about the static
  // state, as AxialRod, ShockSub and BitRock do (parameter end_prestress = 1). Otherwise they must
  // supply the absolute compression P_1 and P_N.
  bool end_prestress = false;
};

class AxialLateralCoupling {
 public:
  // `shortening[k]`: G_k over `coordinates` (symmetric, size coordinates x coordinates).
  AxialLateralCoupling(std::string owner, SourceLocation where, AxialChainSpec spec,
                       std::vector<LateralCoordinate> coordinates, std::vector<Eigen::MatrixXd> shortening);

  static bool is_port(const std::string& port) { return port == "top" || port == "bottom"; }
  PortRef port(const std::string& port) const;  // "top" / "bottom"; the end type when top_end / bottom_end fix it
  std::optional<double> initial_displacement(const std::string& port, const BuildContext& ctx) const;
  // Reads which ends are connected, their resolved end types and their peers' initial displacements,
  // then adds the chain.
  void build(const BuildContext& ctx);

  // Outputs "top.displacement", "bottom.velocity", "segment<k>.force" (total compression), "axial_force"
  // (mean over segments), "shortening" (sum s_k); nullptr for any other name.
  std::shared_ptr<OutputFunction> output(const std::string& name) const;
  static std::vector<std::string> output_names(std::size_t segments);
  std::vector<std::string> notes() const;

  std::size_t segments() const { return spec_.segment_length.size(); }
  const AxialChainSpec& chain() const { return spec_; }
  // sum_k s_k at eta (the chord shortening 1/2 int w'^2 ds) [m].
  double shortening(const std::vector<double>& eta) const;
  double node_mass(std::size_t j) const;
  // Constant downward force on node j: node_load, plus the end prestress with end_prestress [N].
  double node_load(std::size_t j) const;
  bool top_is_spring() const { return top_used_ && top_spring_; }  // after build()
  bool bottom_is_spring() const { return bottom_used_ && bottom_spring_; }

  std::string node_junction(std::size_t j) const { return owner_ + ".axial.v" + std::to_string(j); }
  std::string spring_element(std::size_t k) const { return owner_ + ".axial.k" + std::to_string(k); }
  std::string force_junction(std::size_t k) const { return owner_ + ".axial.f" + std::to_string(k); }
  std::string coupling_element(std::size_t k, std::size_t c) const {
    return force_junction(k) + "." + coordinates_[c].label;
  }
  std::string top_sensor() const { return owner_ + ".axial.x"; }

  // The axial parameters every beam component with axial DOFs takes (axial_segments, top_end, bottom_end,
  // axial_damping_per_length, end_prestress), for its ComponentInfo.
  static std::vector<ParameterInfo> parameters();
  static std::vector<PortInfo> ports();
  static std::vector<OutputInfo> outputs();

 private:
  void build(BondGraph& graph) const;
  double tributary_share(std::size_t j, const std::vector<double>& per_segment) const;
  std::vector<double> initial_compression() const;

  std::string owner_;
  SourceLocation where_;
  AxialChainSpec spec_;
  std::vector<LateralCoordinate> coordinates_;
  std::vector<Eigen::MatrixXd> G_;
  bool top_used_ = false, bottom_used_ = false;
  bool top_spring_ = false, bottom_spring_ = false;  // end types in effect, from build()
  std::optional<double> u_top0_, u_bottom0_;
};

// The axial DOFs of an FE-mode beam (MultiSpanBha, Bha): N equal segments from the top (s = L) down to
// the bit, stiffness and mass over what each crosses (springs in series), prestress = the compression
// -N_eff at the segment's middle, held by each interior node's buoyed weight (the prestress difference of
// its neighbours). G_k = int_k phi_n' phi_m' ds by 3-point Gauss between FE nodes and `breakpoints`
// (exact: a quartic per element, EA and rho A constant between breakpoints). The modal displacements
// must be the C-field `field` (ports plane * modes + n - 1) whose stiffness is the FE modal stiffness
// plus `geometric` in each plane's block (the prestress's share, which the coupling applies again).
struct FeAxialInput {
  const fe::BeamModes* beam = nullptr;
  std::size_t modes = 0, planes = 1, segments = 0;
  std::function<double(double)> axial_stiffness;  // E A(s) [N]
  std::function<double(double)> mass_per_length;  // rho A(s), steel only [kg/m]
  std::function<double(double)> area;             // A(s), steel [m^2]; empty: AxialChainSpec::segment_volume unknown
  std::function<double(double)> compression;      // -N_eff(s) [N]
  std::vector<double> breakpoints;                // where E A or rho A change [m from the bit]
  // Lumped items (position from the bit [m], mass [kg]) added to the mass of the segment holding them.
  std::vector<std::pair<double, double>> point_masses;
  double damping_per_length = 0;
  std::optional<bool> top_spring, bottom_spring;                          // as AxialChainSpec's
  bool end_prestress = false;                                             // AxialChainSpec::end_prestress
  std::function<std::string(std::size_t plane, std::size_t n)> junction;  // mode n's 1-junction, n from 1
  std::string field;
  std::size_t initial_mode = 1;  // plane x
  double initial_amplitude = 0;
};
struct FeAxial {
  AxialLateralCoupling coupling;
  Eigen::MatrixXd geometric;  // modes x modes: sum_k P_k G_k
};
FeAxial make_fe_axial_coupling(const std::string& owner, const SourceLocation& where, const FeAxialInput& in);

// The part of FeAxialInput every FE-mode beam reads the same way from its parameters: axial_segments,
// modes, planes, axial_damping_per_length, top_end / bottom_end, end_prestress, initial_mode and
// initial_amplitude, with the component's mode junctions and modal C-field. The caller adds the beam and
// what its sections give: stiffness, mass, area, compression, breakpoints, point masses.
FeAxialInput read_axial_options(const ComponentArgs& a,
                                std::function<std::string(std::size_t plane, std::size_t n)> junction,
                                std::string field);

}  // namespace drillbond::components
