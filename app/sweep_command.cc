// Placeholder registration until the sweep/merge commands land (see issue on sweeps).
#include "app/commands.h"

namespace drillbond::app {
void add_sweep_commands(CLI::App&, int&) {}
}  // namespace drillbond::app
