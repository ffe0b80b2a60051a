#pragma once
// An n-port field law written as n expressions of the port inputs (q1..qn, p1..pn or f1..fn).
#include <memory>
#include <string>
#include <vector>

#include "graph/law.h"

namespace drillbond::xml {

class FieldExpressionLaw final : public Law {
 public:
  FieldExpressionLaw(const std::vector<std::string>& expressions, const std::string& input_prefix,
                     const std::map<std::string, double>& parameters);
  void evaluate(const double* in, double* out, const LawContext& ctx) const override;
  std::shared_ptr<Law> bind(const StateResolver& states) const override;
  std::shared_ptr<Law> make_run_copy() const override;
  bool depends_on_time() const override;
  bool depends_on_state() const override;
  // The parts' delay() calls (graph/law.h).
  double history_span() const override;
  double min_delay() const override;
  std::string describe(const std::vector<std::string>& input_names) const override;

 private:
  FieldExpressionLaw(std::size_t ports, std::string input_prefix)
      : Law(ports, ports), prefix_(std::move(input_prefix)) {}
  std::vector<std::unique_ptr<ExpressionLaw>> parts_;
  std::string prefix_;
};

}  // namespace drillbond::xml
