#pragma once
// Turns the model's <plot> declarations and run results into SVG/PNG files (plot/ library).
#include <optional>
#include <string>
#include <vector>

#include "app/run.h"

namespace drillbond::app {

// Plots without cases="all": one file per plot in the run's folder. Returns the files written.
// default_from (`simulate --from`) starts the window of plots without a from attribute.
std::vector<std::string> write_run_plots(const xml::ModelSpec& spec, const RunReport& run, const std::string& dir,
                                         std::vector<std::string>& warnings, std::optional<double> default_from = {});
// Plots with cases="all": every case overlaid, one file in `dir`.
std::vector<std::string> write_overlay_plots(const xml::ModelSpec& spec, const std::vector<RunReport>& runs,
                                             const std::string& dir, std::vector<std::string>& warnings,
                                             std::optional<double> default_from = {});

}  // namespace drillbond::app
