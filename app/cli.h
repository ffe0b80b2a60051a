#pragma once
// The whole command line behind main(): kept in the library so main.cc does not parse CLI11.

namespace drillbond::app {

// Parses argv, runs the chosen sub-command and returns the process exit code (see ExitCode).
int run_cli(int argc, char** argv);

}  // namespace drillbond::app
