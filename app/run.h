#pragma once
// One simulation run of a model (one case): build, integrate, stream results.csv and energy.csv,
// write run.json. Shared by `simulate` and `sweep`.
#include <atomic>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/integrator.h"
#include "xml/model_file.h"

namespace drillbond::app {

struct RunOptions {
  std::map<std::string, double> overrides;
  std::optional<double> t_end, dt_out, accuracy, max_step;
  std::optional<std::string> integrator;
  std::optional<bool> events;
  std::string out_dir;      // empty: keep results in memory only
  bool quiet = false;
  const std::atomic<bool>* interrupt = nullptr;
  std::string label = "simulate";
};

struct RunReport {
  std::string case_name;
  bool ok = false;
  std::string message;             // why it stopped, when not ok
  IntegratorStats stats;
  std::vector<std::string> header;  // "time", then probe names
  std::vector<std::string> units;   // per column
  std::vector<std::vector<double>> columns;  // column-major results, same order as header
  double max_relative_residual = 0;  // energy audit, over all output times
  double final_residual = 0;
  std::vector<std::string> notes;
  std::map<std::string, double> parameters;
  xml::SimulationSettings simulation;
};

// A run whose results cannot be held in memory (exit 4, kOutOfMemory).
class OutOfMemory : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

RunReport run_model(const xml::ModelSpec& spec, const RunOptions& options);

// Metric over a column: "max_abs(F_c)", "max(x)", "min(x)", "rms(x)", "final(x)", "mean(x)",
// "count_rising(x)" (number of 0 -> positive transitions, e.g. of in_contact). Throws
// std::invalid_argument naming the unknown function or column.
double evaluate_metric(const RunReport& run, const std::string& expression);

}  // namespace drillbond::app
