// The drillbond command line: the top-level app, its sub-commands and the exit-code mapping.
#include "app/cli.h"

#include <iostream>
#include <new>

#include "app/commands.h"
#include "app/output.h"
#include "app/run.h"
#include "graph/diagnostics.h"

namespace drillbond::app {

int run_cli(int argc, char** argv) {
  CLI::App app{
      "drillbond: drillstring vibration models as bond graphs.\n"
      "Write a model in XML, then simulate it, print its equations, its modes or its graph."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "drillbond " DRILLBOND_VERSION);
  int exit_code = kOk;
  add_simulate_command(app, exit_code);
  add_inspect_commands(app, exit_code);
  add_sweep_commands(app, exit_code);
  add_bha_command(app, exit_code);
  add_static_command(app, exit_code);
  add_upgrade_command(app, exit_code);
  install_signal_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kUsage;
  } catch (const xml::CommandLineSettingError& e) {
    // A usage error like CLI11's own (the message starts with the option at fault), exit 2.
    std::cerr << e.what() << "\nRun with --help for more information.\n";
    return kUsage;
  } catch (const OutOfMemory& e) {
    std::cerr << "drillbond: " << e.what() << "\n";
    return kOutOfMemory;
  } catch (const std::bad_alloc&) {
    std::cerr << "drillbond: out of memory (std::bad_alloc); files written so far are kept as .partial. Reduce "
                 "the model size (segments, elements_per_span, modes) or the output rows (t_end / dt_out)\n";
    return kOutOfMemory;
  } catch (const Cancelled& e) {
    std::cerr << "drillbond: " << e.what() << "\n";
    return kInterrupted;
  } catch (const ModelError& e) {
    std::cerr << e.what() << "\n";
    return kModelError;
  } catch (const OutputError& e) {
    std::cerr << "error: " << e.what() << " (previous results kept)\n";
    return kOutputError;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kModelError;
  }
  return exit_code;
}

}  // namespace drillbond::app
