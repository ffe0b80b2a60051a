#pragma once
// RotatingUnbalance: a mass m_e at radius e turning at Omega (counter-clockwise, x -> y) in two lateral
// planes: F_x = m_e e Omega^2 cos(Omega t + phase), F_y = m_e e Omega^2 sin(Omega t + phase), two effort
// sources at ports "x" and "y". See docs/components/RotatingUnbalance.md.
#include <string>

#include "components/component.h"

namespace drillbond::components {

class RotatingUnbalance final : public Component {
 public:
  explicit RotatingUnbalance(const ComponentArgs& args);
  PortRef use_port(const std::string& port) override;
  void build(BondGraph& graph) override;
  std::shared_ptr<OutputFunction> output(const std::string& name) const override;
  double omega() const { return omega_; }
  double force_amplitude() const { return m_ * e_ * omega_ * omega_; }

 private:
  double m_, e_, omega_, phi_;
  bool connected_[2] = {false, false};
};

void register_rotating_unbalance();

}  // namespace drillbond::components
