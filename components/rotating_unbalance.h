#pragma once
// RotatingUnbalance: a mass m_e at radius e turning at Omega (counter-clockwise, x -> y) in two lateral
// planes: F_x = m_e e Omega^2 cos(Omega t + phase), F_y = m_e e Omega^2 sin(Omega t + phase), two effort
// sources at ports "x" and "y". See docs/components/RotatingUnbalance.md.
#include <optional>
#include <string>

#include "components/force_source.h"
#include "components/unbalance_coupling.h"

namespace drillbond::components {

// With the optional `spin` port connected the mass turns with that rotation (angle theta integrated from
// its flow Omega): (F_x, F_y) = m_e e Omega^2 (cos, sin)(theta + phase), and the rotation carries the
// reaction torque (components/unbalance_coupling.h).
class RotatingUnbalance final : public ForceSource {
 public:
  explicit RotatingUnbalance(const ComponentArgs& args);
  static ComponentInfo info();
  PortRef port(const std::string& port) const override;
  void build(const BuildContext& ctx) override;
  std::shared_ptr<OutputFunction> output(const std::string& name) const override;
  std::vector<std::string> notes() const override;
  double omega() const { return omega_; }
  double force_amplitude() const { return m_ * e_ * omega_ * omega_; }

 private:
  LawPtr force_law(const std::string& port) const override;
  double m_, e_, omega_, phi_;
  bool rpm_given_;
  std::optional<SpinCoupledUnbalance> spin_;  // set by build when the spin port is connected
};

}  // namespace drillbond::components
