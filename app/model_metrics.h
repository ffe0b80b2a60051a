#pragma once
// The model's <metric> elements evaluated on a complete run (metrics.csv), and the time windows of
// <metric> and <plot> elements (their from/to expressions, or the `--from` default start).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/run.h"
#include "app/time_window.h"

namespace drillbond::app {

// Window from the element's from/to expressions (parameters of the run); an empty from takes
// default_from. Throws ModelError at `where` for a bad expression or from > to.
TimeWindow resolve_window(const std::string& from_expr, const std::string& to_expr, std::optional<double> default_from,
                          const std::map<std::string, double>& parameters, const SourceLocation& where,
                          const std::string& what);

// Checks every <metric>'s function and column against the model's probes before any run.
// Throws ModelError naming the file, line and the metric at fault.
void check_model_metrics(const xml::ModelSpec& spec);

struct MetricValue {
  std::string name, expression, unit;
  double value = 0;
  TimeWindow window;
};

std::vector<MetricValue> evaluate_model_metrics(const xml::ModelSpec& spec, const RunReport& run,
                                                std::optional<double> default_from);

// Unit of FUNCTION(column) given the column's unit: counts have none, rates 1/s, fractions 1.
std::string metric_unit(const std::string& function, const std::string& column_unit);

// metrics.csv of one run: metric,value,unit,from,to,expression (open window edges empty).
std::string metrics_csv(const std::vector<MetricValue>& values);

}  // namespace drillbond::app
