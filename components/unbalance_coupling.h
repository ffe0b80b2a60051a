#pragma once
// The rotation-coupled unbalance shared by MassImbalance and RotatingUnbalance when their optional `spin`
// port is connected: the unbalance turns with the rotation the port connects to (angle theta integrated from
// its flow Omega) instead of at a constant rpm, and loads it with the reaction torque of the work it does
// on the string. See docs/components/RotatingUnbalance.md, "Coupled to the rotation".
#include <string>
#include <vector>

#include "components/component.h"

namespace drillbond::components {

// R-field law, resistance form, n + 1 ports: flows (v_1 .. v_n, Omega) -> efforts (-F_1 .. -F_n, T) with
// F_k = m e Omega^2 cos(theta + phase_k) (the centrifugal force's component in plane k, pushed into the
// point) and T = m e Omega sum_k v_k cos(theta + phase_k). The power in, -F.v + T Omega, is zero: the field
// passes the work of the unbalance force from the rotation to the string and stores or dissipates nothing
// (a gyrator modulated by its own flow). Reads theta from the angle sensor's state.
class UnbalanceCouplingLaw final : public Law {
 public:
  UnbalanceCouplingLaw(std::string angle_element, double mass_radius, std::vector<double> plane_phases);
  void evaluate(const double* in, double* out, const LawContext& ctx) const override;
  LawPtr bind(const StateResolver& states) const override;
  bool depends_on_state() const override { return true; }
  std::string describe(const std::vector<std::string>& input_names) const override;

 private:
  std::string angle_;
  std::size_t itheta_ = 0;
  double me_;
  std::vector<double> phases_;
};

// The fragment and outputs of a spin-coupled unbalance of component `owner`: 1-junction `<owner>.spin`
// (the port's element) with the angle sensor `<owner>.angle` (a C with zero law, state theta) and the
// coupling R-field `<owner>.coupling`, bonded from each connected plane's 1-junction (the element the plane
// port names) and from the spin junction, in that order.
class SpinCoupledUnbalance {
 public:
  struct Plane {
    std::string port;     // "x", "y", "port"
    std::string element;  // the 1-junction the port's connection bonds to
    double phase = 0;     // theta + phase is the unbalance's angle from this plane
  };
  SpinCoupledUnbalance(std::string owner, SourceLocation where, double mass_radius)
      : owner_(std::move(owner)), where_(std::move(where)), me_(mass_radius) {}
  static std::string spin_element(const std::string& owner) { return owner + ".spin"; }
  // The error of an unbalance with neither a constant 'rpm' nor a connected 'spin' port.
  static std::string missing_rpm_message(const std::string& owner) {
    return "needs 'rpm' (the constant rotary speed) unless its 'spin' port is connected to a rotation: "
           "<connect from=\"pipe.bottom\" to=\"" +
           owner + ".spin\"/>";
  }
  std::string angle_element() const { return owner_ + ".angle"; }
  std::string coupling_element() const { return owner_ + ".coupling"; }
  void build(BondGraph& graph, std::vector<Plane> planes);
  // "force<suffix>", "power<suffix>" of a connected plane port; "angle", "angular_velocity", "torque".
  // nullptr for any other name.
  std::shared_ptr<OutputFunction> output(const std::string& name, bool single_port) const;

 private:
  std::string owner_;
  SourceLocation where_;
  double me_;
  std::vector<Plane> planes_;
};

}  // namespace drillbond::components
