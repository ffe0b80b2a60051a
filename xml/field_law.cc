#include "xml/field_law.h"

#include <algorithm>

namespace drillbond::xml {

FieldExpressionLaw::FieldExpressionLaw(const std::vector<std::string>& expressions, const std::string& prefix,
                                       const std::map<std::string, double>& parameters)
    : Law(expressions.size(), expressions.size()), prefix_(prefix) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < expressions.size(); ++k) names.push_back(prefix + std::to_string(k + 1));
  for (const auto& e : expressions) parts_.push_back(std::make_unique<ExpressionLaw>(e, names, parameters));
}

void FieldExpressionLaw::evaluate(const double* in, double* out, const LawContext& ctx) const {
  for (std::size_t k = 0; k < parts_.size(); ++k) parts_[k]->evaluate(in, out + k, ctx);
}

std::shared_ptr<Law> FieldExpressionLaw::bind(const StateResolver& states) const {
  if (!depends_on_state()) return nullptr;
  std::shared_ptr<FieldExpressionLaw> law(new FieldExpressionLaw(parts_.size(), prefix_));
  for (const auto& p : parts_) {
    auto bound = p->bound_copy(states);
    law->parts_.push_back(bound ? std::move(bound) : p->copy());
  }
  return law;
}

std::shared_ptr<Law> FieldExpressionLaw::make_run_copy() const {
  std::shared_ptr<FieldExpressionLaw> law(new FieldExpressionLaw(parts_.size(), prefix_));
  for (const auto& p : parts_) law->parts_.push_back(p->copy());
  return law;
}

bool FieldExpressionLaw::depends_on_time() const {
  for (const auto& p : parts_)
    if (p->depends_on_time()) return true;
  return false;
}

bool FieldExpressionLaw::depends_on_state() const {
  for (const auto& p : parts_)
    if (p->depends_on_state()) return true;
  return false;
}

double FieldExpressionLaw::history_span() const {
  double span = 0;
  for (const auto& p : parts_) span = std::max(span, p->history_span());
  return span;
}

double FieldExpressionLaw::min_delay() const {
  double shortest = 0;
  for (const auto& p : parts_)
    if (const double d = p->min_delay(); d > 0) shortest = shortest > 0 ? std::min(shortest, d) : d;
  return shortest;
}

std::string FieldExpressionLaw::describe(const std::vector<std::string>& input_names) const {
  std::string s = "(";
  for (std::size_t k = 0; k < parts_.size(); ++k) s += (k ? "; " : "") + parts_[k]->expression();
  s += ")";
  for (std::size_t k = 0; k < input_names.size(); ++k)
    s += (k ? ", " : "  [") + prefix_ + std::to_string(k + 1) + " = " + input_names[k];
  return s + (input_names.empty() ? "" : "]");
}

}  // namespace drillbond::xml
