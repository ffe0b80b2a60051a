// sweep (parameter grids, shardable) and merge (shard files -> one table). See docs/cli.md.
#include <iostream>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "app/sweep.h"

namespace drillbond::app {

namespace {

struct SweepArgs {
  std::string model, out_dir, analysis = "modes", shard, codegen;
  std::vector<std::string> ranges, metrics, sets, vlines;
  std::optional<double> from;
  unsigned threads = 0;
  int modes = 5;
  bool quiet = false, no_plots = false;
};

CLI::Validator validator(std::string desc, std::string (*parse)(const std::string&)) {
  return CLI::Validator([parse](std::string& s) { return parse(s); }, std::move(desc));
}

}  // namespace

void add_sweep_commands(CLI::App& app, int& exit_code) {
  {
    auto a = std::make_shared<SweepArgs>();
    auto* cmd = app.add_subcommand("sweep",
                                   "Run a model over a grid of parameter values (modes or simulations), optionally one "
                                   "shard of it, and write DIR/sweep.csv");
    cmd->add_option("model", a->model, "Model file (XML)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--range", a->ranges,
                    "Swept parameter NAME=START:STOP:COUNT (COUNT evenly spaced values; repeatable: the grid is the "
                    "Cartesian product, first range slowest)")
        ->required()
        ->check(validator("NAME=START:STOP:COUNT", [](const std::string& s) {
          SweepRange r;
          return parse_range(s, r);
        }));
    cmd->add_option("--analysis", a->analysis,
                    "modes (linearise at the initial state) or simulate (integrate and measure)")
        ->check(CLI::IsMember({"modes", "simulate"}));
    cmd->add_option(
           "--metric", a->metrics,
           "simulate: NAME=FUNCTION(column), FUNCTION one of max_abs, max, min, rms, final, mean, count_rising, "
           "rate_rising, fraction_positive, stick_slip_severity, count_falling, time_nonpositive (repeatable; default "
           "max_abs of every probe)")
        ->check(validator("NAME=FUNC(column)", [](const std::string& s) {
          std::string n, e;
          return parse_metric(s, n, e);
        }));
    cmd->add_option("--from", a->from,
                    "simulate: evaluate the metrics over the samples with t >= T [s] (steady state)");
    cmd->add_option("--vline", a->vlines,
                    "Reference line on the sweep plots at an expression of the model's parameters, e.g. a buckling "
                    "load (repeatable)");
    cmd->add_option("-j,--jobs", a->threads, "Worker threads (default: number of hardware threads)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--shard", a->shard, "Run only shard K of N: the points with index % N == K-1 (1 <= K <= N)")
        ->check(validator("K/N", [](const std::string& s) {
          int k = 0, n = 0;
          return parse_shard(s, k, n);
        }));
    cmd->add_option("--set", a->sets, "Fixed parameter override NAME=VALUE (repeatable; the ranges take precedence)");
    cmd->add_option("--modes", a->modes, "modes: number of modes per point in the table (default 5)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("-o,--output", a->out_dir, "Output folder")->required();
    cmd->add_flag("--no-plots", a->no_plots, "Do not write the sweep plots");
    cmd->add_option("--codegen", a->codegen,
                    "simulate: on (default) = compile the RHS to native code, once per model structure for all "
                    "points; off = interpreter (overrides <simulation codegen>)")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_flag("-q,--quiet", a->quiet, "No progress or summary output");
    cmd->callback([a, &exit_code] {
      SweepOptions o;
      o.model = a->model;
      o.out_dir = a->out_dir;
      o.analysis = a->analysis;
      o.sets = a->sets;
      o.threads = a->threads;
      o.modes = a->modes;
      o.quiet = a->quiet;
      o.plots = !a->no_plots;
      o.from = a->from;
      o.vlines = a->vlines;
      if (o.from && o.analysis != "simulate")
        throw CLI::ValidationError("--from", "--from goes with --analysis simulate");
      if (!a->codegen.empty()) o.codegen = a->codegen == "on";
      for (const auto& s : a->ranges) {
        SweepRange r;
        if (auto e = parse_range(s, r); !e.empty()) throw CLI::ValidationError("--range", e);
        o.ranges.push_back(r);
      }
      for (const auto& s : a->metrics) {
        Metric m;
        if (auto e = parse_metric(s, m.name, m.expression); !e.empty()) throw CLI::ValidationError("--metric", e);
        o.metrics.push_back(m);
      }
      if (!a->shard.empty())
        if (auto e = parse_shard(a->shard, o.shard_k, o.shard_n); !e.empty()) throw CLI::ValidationError("--shard", e);
      exit_code = run_sweep(o);
    });
  }
  {
    auto files = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    auto* cmd = app.add_subcommand("merge", "Merge sweep shard files (same header) into one table sorted by point");
    cmd->add_option("files", *files, "Shard CSV files (sweep.shard-K-of-N.csv, or sweep.partial.csv)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", *out, "Merged CSV file")->required();
    cmd->callback([files, out, &exit_code] {
      const auto n = merge_sweep_files(*files, *out);
      std::cout << "merged " << n << " rows from " << files->size() << " file" << (files->size() == 1 ? "" : "s")
                << " into " << *out << "\n";
      exit_code = kOk;
    });
  }
}

}  // namespace drillbond::app
