#pragma once
// HoistingSpring: the surface boundary of the axial drillstring model: hook, derrick and drill-line
// stiffness k and damping c to ground, with an optional top-drive / travelling-block mass m; the
// ground end may be lowered at a constant feed rate (the driller paying out line while drilling). See
// docs/components/HoistingSpring.md.
#include <optional>
#include <string>

#include "components/component.h"

namespace drillbond::components {

class HoistingSpring final : public Component {
 public:
  explicit HoistingSpring(const ComponentArgs& args);

  static ComponentInfo info();
  PortRef port(const std::string& port) const override;
  void build(const BuildContext& ctx) override;
  std::shared_ptr<OutputFunction> output(const std::string& name) const override;
  std::optional<double> initial_displacement(const std::string& port, const BuildContext& ctx) const override;
  std::vector<ReactionReport> reactions() const override;

  double stiffness() const { return k_; }
  double damping() const { return c_; }
  double mass() const { return m_; }
  double feed_rate() const { return feed_; }

  std::string port_junction() const { return id() + ".port"; }     // 1: downward velocity of the hook
  std::string spring_element() const { return id() + ".spring"; }  // C, state = hook displacement
  std::string damper_element() const { return id() + ".damper"; }  // R (absent when c = 0)
  std::string mass_element() const { return id() + ".mass"; }      // I (absent when m = 0)
  // With a feed rate V: 0-junction between the hook and the spring, its branch to the lowered ground
  // (Sf of flow -V), and the 1-junction of spring and damper whose flow is the deflection rate v - V.
  std::string feed_junction() const { return id() + ".feed"; }
  std::string feed_source() const { return id() + ".lowering"; }
  std::string spring_junction() const { return id() + ".deflection"; }

 private:
  double k_ = 0, c_ = 0, m_ = 0, u0_ = 0, feed_ = 0;
};

}  // namespace drillbond::components
