#pragma once
// Sub-commands of the drillbond CLI. Each add_* registers its options and callback on the app.
#include <CLI/CLI.hpp>

#include <atomic>

#include "numerics/cancellation.h"
#include "xml/model_file.h"

namespace drillbond::app {

// Exit codes (docs/cli.md): 0 ok, 1 bad model or input, 2 bad command line, 3 run failed
// numerically (partial results kept), 4 results could not be written (disk full, I/O error,
// target not a regular file, output folder in use; previous results kept), 5 out of memory
// (partial results kept), 130 interrupted (partial results kept).
enum ExitCode {
  kOk = 0,
  kModelError = 1,
  kUsage = 2,
  kRunFailed = 3,
  kOutputError = 4,
  kOutOfMemory = 5,
  kInterrupted = 130
};

std::atomic<bool>& interrupt_flag();  // = cancel_flag() (numerics/cancellation.h)
void install_signal_handlers();

void add_simulate_command(CLI::App& app, int& exit_code);
void add_inspect_commands(CLI::App& app, int& exit_code);  // equations, modes, dot, components, integrators
void add_sweep_commands(CLI::App& app, int& exit_code);    // sweep, merge
void add_bha_command(CLI::App& app, int& exit_code);       // bha (app/bha_command.cc)
void add_static_command(CLI::App& app, int& exit_code);    // static (app/static_command.cc)
void add_upgrade_command(CLI::App& app, int& exit_code);   // upgrade (app/upgrade_command.cc)

// "NAME=VALUE" pairs from --set, in order; VALUE may use the model's parameters and earlier --set
// names. Throws CLI::ValidationError.
std::map<std::string, double> parse_sets(const std::vector<std::string>& sets, const xml::ModelSpec& spec);

}  // namespace drillbond::app
