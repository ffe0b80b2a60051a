#pragma once
// One simulation run of a model (one case): build, integrate, stream results.csv and energy.csv
// (or results.h5), write run.json. Shared by `simulate` and `sweep`.
#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/time_window.h"
#include "sim/integrator.h"
#include "xml/model_file.h"

namespace drillbond::app {

class OutputSet;
struct RunReport;

struct RunOptions {
  std::map<std::string, double> overrides;
  xml::SimulationOverrides simulation;  // command-line settings, validated with the file's
  std::string out_dir;                  // empty: keep results in memory only
  // Hold every output row in memory (RunReport::columns: plots, metrics, the Python result). Off,
  // the rows are only streamed to the results files and memory stays bounded whatever t_end is.
  bool keep_samples = true;
  bool quiet = false;
  const std::atomic<bool>* interrupt = nullptr;
  std::string label = "simulate";
  std::string case_name;            // recorded in run.json
  std::vector<std::string> probes;  // columns written to the results file (empty: every probe)
  bool units_in_header = false;     // CSV header cells "name [unit]"
  // The energy audit at every output sample (RunReport's residuals and warning, energy.csv). Off, it
  // is skipped and the residuals are NaN; the model keeps the audit's two quadrature states, so the
  // steps and results are the same bit for bit. Only for runs that read none of it and write no
  // files (sweeps: their metrics read probe columns only); with out_dir set, run_model refuses it.
  bool energy_audit = true;
  // Shared by the runs of a sweep: compiles of the same structure reuse its causal assignment.
  std::shared_ptr<CompileCache> compile_cache;
  // Called after the model is built and before any file is created (validate plots: a throw
  // leaves the folder untouched).
  std::function<void(const RunReport&)> on_built;
  // Called for a complete run whose results files are written and synced but not yet renamed:
  // stage more files (plots) into the set; they are committed together, run.json last.
  std::function<void(const RunReport&, OutputSet&)> before_commit;
};

// A run whose energy audit residual exceeds this fraction of the energy scale gets a warning (stderr,
// a note in run.json); it still completes with exit 0 (docs/cli.md "Energy audit warning").
inline constexpr double kEnergyAuditWarning = 0.01;

struct RunReport {
  std::string case_name;
  bool ok = false;
  std::string message;      // why it stopped, when not ok
  std::string stop_reason;  // to_string(StopReason), or "write failed"
  double t_stop = 0;
  bool output_failed = false;      // a results file could not be written (message says why; exit 4)
  std::vector<std::string> files;  // files committed into the output folder
  IntegratorStats stats;
  std::vector<std::string> header;           // "time", then probe names
  std::vector<std::string> units;            // per column
  std::vector<std::vector<double>> columns;  // column-major results, same order as header
  double max_relative_residual = 0;          // energy audit, over all output times (NaN: audit off)
  double final_residual = 0;
  std::string energy_warning;  // set when max_relative_residual > kEnergyAuditWarning
  std::vector<std::string> notes;
  bool generated_rhs = false;  // the run's RHS was generated code (else the interpreter); run.json `rhs`
  std::map<std::string, double> parameters;
  xml::SimulationSettings simulation;
};

// Largest size of the output rows a run holds in memory (keep_samples), unless the environment
// variable DRILLBOND_SAMPLE_MEMORY_LIMIT gives another number of bytes: a larger run is refused at
// t = 0 (exit 5) with advice, instead of taking the machine's memory.
inline constexpr double kDefaultSampleMemoryLimit = 2e9;
double sample_memory_limit();

// A run whose results cannot be held in memory (exit 5, kOutOfMemory).
class OutOfMemory : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The integrator names (sim's catalogue) for xml::BuildOptions::integrators and
// xml::simulation_settings: an unknown name is refused when the model is built, before compile.
const std::vector<std::string>& integrator_names();

// Throws ModelError for a bad model or settings (before any file is written) and OutputError when
// the output folder cannot be used; a write failure during the run is reported in the RunReport.
RunReport run_model(const xml::ModelSpec& spec, const RunOptions& options);

// Metric over a column's samples inside the window (default: every sample): "max_abs(F_c)",
// "rms(F_c)", "count_rising(in_contact)", "rate_rising(in_contact)", ... (window_metric_functions()).
// Throws std::invalid_argument naming the unknown function or column.
double evaluate_metric(const RunReport& run, const std::string& expression, const TimeWindow& window = {});

}  // namespace drillbond::app
