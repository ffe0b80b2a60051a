#pragma once
// Parameter sweeps over a Cartesian grid (`drillbond sweep`) and merging of shard files
// (`drillbond merge`). See docs/cli.md.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace drillbond::app {

// "NAME=START:STOP:COUNT": COUNT values spaced evenly from START to STOP (COUNT 1 = START).
struct SweepRange {
  std::string name;
  double start = 0, stop = 0;
  long count = 1;
  std::vector<double> values() const;
};

// Parsers used by the CLI validators. They return an error message, or an empty string and fill out.
std::string parse_range(const std::string& text, SweepRange& out);
std::string parse_shard(const std::string& text, int& k, int& n);  // "K/N", 1 <= K <= N
std::string parse_metric(const std::string& text, std::string& name, std::string& expression);  // NAME=FUNC(col)

struct Metric {
  std::string name, expression;
};

struct SweepOptions {
  std::string model, out_dir;
  std::vector<SweepRange> ranges;
  std::string analysis = "modes";  // "modes" or "simulate"
  std::vector<Metric> metrics;     // simulate: empty = max_abs of every probe
  std::vector<std::string> sets;   // NAME=VALUE (the ranges override these)
  unsigned threads = 0;            // 0 = std::thread::hardware_concurrency()
  int shard_k = 1, shard_n = 1;
  int modes = 5;
  bool quiet = false;
  bool plots = true;
  std::optional<bool> codegen;  // --codegen on|off for simulate sweeps
};

// Point index -> value of each range (row-major, first range slowest).
std::vector<double> grid_point(const std::vector<SweepRange>& ranges, std::size_t index);
std::size_t grid_size(const std::vector<SweepRange>& ranges);

// Runs the sweep; returns an ExitCode. Throws ModelError / std::exception for bad models.
int run_sweep(const SweepOptions& options);

// Merges shard CSV files into out (sorted by the "point" column). Throws std::runtime_error on
// header mismatches and duplicate points; warns on stderr about gaps. Returns the number of rows.
std::size_t merge_sweep_files(const std::vector<std::string>& files, const std::string& out,
                              std::vector<std::string>* warnings = nullptr);

}  // namespace drillbond::app
