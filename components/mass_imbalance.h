#pragma once
// MassImbalance: a rotating unbalance m_e at radius e turning at Omega, projected on one lateral
// plane: F(t) = m_e e Omega^2 cos(Omega t + phase), applied as an effort source at a span point.
// See docs/components/MassImbalance.md.
#include <optional>
#include <string>

#include "components/force_source.h"
#include "components/unbalance_coupling.h"

namespace drillbond::components {

// Se law F(t) = amplitude * cos(omega t + phase).
class CosineForceLaw final : public Law {
 public:
  CosineForceLaw(double amplitude, double omega, double phase) : Law(0, 1), a_(amplitude), w_(omega), phi_(phase) {}
  void evaluate(const double*, double* out, const LawContext& ctx) const override;
  bool depends_on_time() const override { return true; }
  std::optional<double> time_average() const override { return 0.0; }
  std::string describe(const std::vector<std::string>& input_names) const override;

 private:
  double a_, w_, phi_;
};

// With the optional `spin` port connected the unbalance turns with that rotation instead (angle theta
// integrated from its flow Omega): F = m_e e Omega^2 cos(theta + phase), and the rotation carries the
// reaction torque (components/unbalance_coupling.h).
class MassImbalance final : public ForceSource {
 public:
  explicit MassImbalance(const ComponentArgs& args);
  static ComponentInfo info();
  PortRef port(const std::string& port) const override;
  void build(const BuildContext& ctx) override;
  std::shared_ptr<OutputFunction> output(const std::string& name) const override;
  std::vector<std::string> notes() const override;

  double omega() const { return omega_; }                               // rad/s
  double force_amplitude() const { return m_ * e_ * omega_ * omega_; }  // N

 private:
  LawPtr force_law(const std::string& port) const override;
  double m_, e_, omega_, phi_;
  bool rpm_given_;
  std::optional<SpinCoupledUnbalance> spin_;  // set by build when the spin port is connected
};

}  // namespace drillbond::components
