#pragma once
// The simulation settings of a run, wherever they come from (<simulation> attributes, the
// `simulate` command line), and the one set of rules they must obey. Each value remembers its
// origin, so a value at fault is reported where the user wrote it: `file:line: error: ...` for the
// model file (exit 1), the option name for the command line (exit 2).
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "graph/diagnostics.h"
#include "sim/integrator.h"

namespace drillbond::xml {

enum class SimulationSetting { TEnd, DtOut, Integrator, Accuracy, MaxStep, Events, Format, Codegen, Start };

const char* attribute_name(SimulationSetting s);  // "t_end", "dt_out", ... (<simulation> attributes)
const char* option_name(SimulationSetting s);     // "--t-end", "--dt-out", ... (`simulate` options)

// Limits (docs/xml-reference.md "<simulation>", docs/cli.md "simulate").
inline constexpr double kMaxOutputRows = 1e8;
inline constexpr double kMinAccuracy = 1e-14, kMaxAccuracy = 0.5;
// max_step below t_end / 1e8 means more than 1e8 steps (the output-row limit; sim's own floor,
// sim/integrator.h minimum_max_step, is the same): a hang, and near the resolution of t
// the integrators' step control fails (Simbody asserts).
inline constexpr double kMaxStepsPerRun = 1e8;

// Whether runs use generated code when neither <simulation codegen> nor --codegen says: on, unless
// the environment variable DRILLBOND_CODEGEN is "off" (a machine without a C compiler, or to time the
// interpreter). Other values than "on" and "off" are ignored.
bool codegen_default();

struct SimulationSettings {
  double t_end = 1.0;
  double dt_out = 0.01;
  std::string integrator = kDefaultIntegrator;
  double accuracy = 1e-6;
  double max_step = 0.0;  // 0: no limit
  bool localize_events = true;
  std::string format = "csv";        // results files: csv (results.csv + energy.csv) or h5 (results.h5)
  bool codegen = codegen_default();  // run the generated RHS (compiler/codegen.h); the interpreter is the fallback
  // Where runs start: "initial" (the states' initial values) or "static" (the static equilibrium,
  // app/static_state.h); start_where is the attribute that chose it, if any.
  std::string start = "initial";
  SourceLocation start_where;

  std::map<SimulationSetting, SourceLocation> in_file;  // set by a <simulation> attribute, there
  std::set<SimulationSetting> from_command_line;        // set (last) by a command-line option
  SourceLocation simulation_element;                    // the <simulation> element, if any
  std::string model_file;
};

// Command-line values; each one given replaces the file's value and takes the blame for it.
struct SimulationOverrides {
  std::optional<double> t_end, dt_out, accuracy, max_step;
  std::optional<std::string> integrator, format;
  std::optional<bool> localize_events, codegen;
};
void apply_overrides(SimulationSettings& settings, const SimulationOverrides& overrides);

// A setting given on the command line broke a rule: the CLI reports it as a usage error (exit 2).
// The message names the option.
class CommandLineSettingError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The rules: t_end and dt_out finite and > 0, at most kMaxOutputRows rows, the integrator one of
// `integrators` (when that is not empty; the caller passes sim's catalogue), accuracy in
// [kMinAccuracy, kMaxAccuracy], format csv or h5, max_step 0 or in [t_end / kMaxStepsPerRun, inf).
// Throws CommandLineSettingError when a value at fault came from the command line, else ModelError
// at the attribute that set it (or the <simulation> element, or the file).
void validate(const SimulationSettings& settings, const std::vector<std::string>& integrators = {});

}  // namespace drillbond::xml
