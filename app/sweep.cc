#include "app/sweep.h"
#include "app/mechanical_modes.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "app/commands.h"
#include "app/mode_classification.h"
#include "app/model_metrics.h"
#include "app/output.h"
#include "app/progress.h"
#include "app/run.h"
#include "app/sweep_heat_map.h"
#include "graph/law.h"
#include "plot/figure.h"
#include "sim/linear_analysis.h"
#include "xml/model_file.h"

namespace drillbond::app {

namespace {

// Sweep points are CPU-bound: threads beyond a few per core only cost stacks and switching.
unsigned max_sweep_threads() { return 4 * std::max(1u, std::thread::hardware_concurrency()); }

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

bool parse_integer(const std::string& s, long& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtol(s.c_str(), &end, 10);
  return end == s.c_str() + s.size();
}

std::string cell(double v) { return std::isnan(v) ? std::string() : format_double(v); }

std::string join(const std::vector<std::string>& cells) {
  std::string s;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k) s += ',';
    s += cells[k];
  }
  return s;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') cur += c;
  }
  out.push_back(cur);
  return out;
}

std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

}  // namespace

double SweepRange::value(std::size_t i) const {
  if (!list.empty()) return list.at(i);
  if (count <= 1) return start;
  const auto c = static_cast<std::size_t>(count);
  if (i == c - 1) return stop;
  const double v = start + (stop - start) * static_cast<double>(i) / static_cast<double>(c - 1);
  // The double nearest the 15-digit decimal: 0:400.527:3 gives 200.2635, not 200.26350000000002
  // (the grid's values are decimals; the arithmetic only adds round-off in the last bit).
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", v);
  return std::strtod(text, nullptr);
}

std::vector<double> SweepRange::values() const {
  std::vector<double> v(static_cast<std::size_t>(std::max(count, 1L)));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = value(i);
  return v;
}

std::string parse_range(const std::string& text, SweepRange& out) {
  const std::string form = "expected NAME=START:STOP:COUNT (e.g. WOB=0:400e3:41), got '" + text + "'";
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return form;
  std::vector<std::string> parts;
  std::istringstream is(text.substr(eq + 1));
  for (std::string p; std::getline(is, p, ':');) parts.push_back(p);
  if (parts.size() != 3) return form;
  SweepRange r;
  r.name = text.substr(0, eq);
  if (!parse_number(parts[0], r.start)) return "range '" + text + "': START '" + parts[0] + "' is not a number";
  if (!parse_number(parts[1], r.stop)) return "range '" + text + "': STOP '" + parts[1] + "' is not a number";
  if (!parse_integer(parts[2], r.count)) return "range '" + text + "': COUNT '" + parts[2] + "' is not an integer";
  if (r.count < 1) return "range '" + text + "': COUNT must be at least 1";
  if (r.count > static_cast<long>(kMaxGridPoints)) return "range '" + text + "': COUNT is too large";
  out = r;
  return {};
}

std::string parse_shard(const std::string& text, int& k, int& n) {
  const std::string form = "expected K/N with 1 <= K <= N (e.g. 2/8), got '" + text + "'";
  const auto sl = text.find('/');
  if (sl == std::string::npos) return form;
  long a = 0, b = 0;
  if (!parse_integer(text.substr(0, sl), a) || !parse_integer(text.substr(sl + 1), b)) return form;
  if (b < 1 || a < 1 || a > b || b > 1000000) return form;
  k = static_cast<int>(a);
  n = static_cast<int>(b);
  return {};
}

std::string parse_metric(const std::string& text, std::string& name, std::string& expression) {
  const auto eq = text.find('=');
  const auto call = eq == std::string::npos ? std::nullopt : xml::parse_metric_call(text.substr(eq + 1));
  if (eq == 0 || !call || text.find('(') < eq)
    return "expected NAME=FUNCTION(column) (e.g. peak_force=max_abs(F_c)), got '" + text + "'";
  const std::string& fn = call->function;
  const auto& fs = window_metric_functions();
  if (std::find(fs.begin(), fs.end(), fn) == fs.end()) {
    std::string list;
    for (const auto& f : fs) list += (list.empty() ? "" : ", ") + f;
    return "metric '" + text + "': unknown function '" + fn + "' (" + list + ")";
  }
  if (const auto problem = xml::output_name_problem(text.substr(0, eq)); !problem.empty())
    return "metric '" + text + "': the name " + problem + " (it is a CSV column and a plot file name)";
  name = text.substr(0, eq);
  expression = text.substr(eq + 1);
  return {};
}

std::size_t grid_size(const std::vector<SweepRange>& ranges) {
  // Multiplied in floating point first: a product of counts can overflow std::size_t (and wrap to 0).
  double n = 1;
  std::string factors;
  for (const auto& r : ranges) {
    n *= static_cast<double>(r.count);
    factors += (factors.empty() ? "" : " x ") + std::to_string(r.count);
  }
  if (n > static_cast<double>(kMaxGridPoints))
    throw CLI::ValidationError("--range", "the grid has " + factors + " = " + format_double(n) + " points, more than " +
                                              std::to_string(kMaxGridPoints) + "; split the sweep into smaller grids");
  return static_cast<std::size_t>(n);
}

std::vector<double> grid_point(const std::vector<SweepRange>& ranges, std::size_t index) {
  std::vector<double> v(ranges.size());
  for (std::size_t r = ranges.size(); r-- > 0;) {
    const auto c = static_cast<std::size_t>(ranges[r].count);
    v[r] = ranges[r].value(index % c);
    index /= c;
  }
  return v;
}

struct SweepPlan::Impl {
  SweepOptions o;
  xml::ModelSpec spec;
  std::map<std::string, double> base;
  std::size_t total = 0;
  std::vector<std::size_t> points;
  std::vector<Metric> metrics;
  std::vector<std::string> metric_units, header;
  std::vector<double> reference_lines;             // --vline values (first point's parameters)
  TimeWindow window;                               // simulate: the metrics' window (--from)
  mutable std::atomic<bool> codegen_noted{false};  // the first point's codegen note (compiled / fallback), once
  std::shared_ptr<CompileCache> compile_cache = std::make_shared<CompileCache>();  // one compile per structure
  bool modes = true;
  // modes: the mechanical modes of grid point 0 (with shapes up to kMaxClassifiedStates states), the
  // numbering every point's modes are matched to by shape (app/mechanical_modes.h, match_modes).
  std::vector<ModeGroup> reference_modes;

  std::map<std::string, double> overrides_for(std::size_t index) const {
    auto ov = base;
    const auto v = grid_point(o.ranges, index);
    for (std::size_t r = 0; r < o.ranges.size(); ++r) ov[o.ranges[r].name] = v[r];
    return ov;
  }
};

SweepPlan::SweepPlan(const SweepOptions& o) : impl_(std::make_unique<Impl>()) {
  auto& p = *impl_;
  p.o = o;
  if (o.ranges.empty()) throw CLI::ValidationError("--range", "at least one --range is required");
  {
    std::map<std::string, int> seen;
    for (const auto& r : o.ranges)
      if (++seen[r.name] > 1) throw CLI::ValidationError("--range", "parameter '" + r.name + "' is swept twice");
  }
  p.modes = o.analysis == "modes";
  if (!p.modes && o.analysis != "simulate")
    throw CLI::ValidationError("--analysis", "expected modes or simulate, got '" + o.analysis + "'");
  if (p.modes && !o.metrics.empty()) throw CLI::ValidationError("--metric", "--metric goes with --analysis simulate");
  if (o.modes < 1) throw CLI::ValidationError("--modes", "must be at least 1");

  p.spec = xml::parse_file(o.model);
  p.base = parse_sets(o.sets, p.spec);
  p.total = grid_size(o.ranges);
  for (std::size_t i = static_cast<std::size_t>(o.shard_k - 1); i < p.total; i += static_cast<std::size_t>(o.shard_n))
    p.points.push_back(i);

  // Build the first point here: unknown parameters and bad models fail before any thread starts,
  // and the probe names and units are known for the header.
  p.metrics = o.metrics;
  if (o.from) p.window.from = *o.from;
  {
    xml::BuildOptions bo;
    bo.overrides = p.overrides_for(p.points.empty() ? 0 : p.points.front());
    bo.compile.cache = p.compile_cache;
    if (!p.modes) bo.integrators = integrator_names();
    const auto b = xml::build(p.spec, bo);
    for (const auto& e : o.vlines) {
      try {
        p.reference_lines.push_back(evaluate_constant_expression(e, b.parameters));
      } catch (const std::invalid_argument& ex) {
        throw CLI::ValidationError("--vline", "'" + e + "': " + ex.what());
      }
    }
    std::vector<std::string> cols{"time"}, units{"s"};
    cols.insert(cols.end(), b.probe_names.begin(), b.probe_names.end());
    units.insert(units.end(), b.probe_units.begin(), b.probe_units.end());
    if (!p.modes) {
      if (p.metrics.empty())
        for (const auto& name : b.probe_names) p.metrics.push_back({"max_abs_" + name, "max_abs(" + name + ")"});
      if (p.metrics.empty())
        throw ModelError({p.spec.file, 0}, "the model has no probes, so a simulate sweep has nothing to measure");
      for (const auto& m : p.metrics) {
        const auto [fn, col] = *xml::parse_metric_call(m.expression);
        const auto it = std::find(cols.begin(), cols.end(), col);
        if (it == cols.end()) {
          std::string list;
          for (const auto& c : cols) list += (list.empty() ? "" : ", ") + c;
          throw CLI::ValidationError("--metric", "metric '" + m.name + "=" + m.expression + "': no column '" + col +
                                                     "' (columns: " + list + ")");
        }
        p.metric_units.push_back(metric_unit(fn, units[static_cast<std::size_t>(it - cols.begin())]));
      }
    }
  }

  if (p.modes) {
    // Grid point 0 in every shard, so shards and merged files number the modes alike.
    xml::BuildOptions bo;
    bo.overrides = p.overrides_for(0);
    bo.compile.energy_audit = false;
    bo.compile.cache = p.compile_cache;
    const auto b = xml::build(p.spec, bo);
    const bool shapes = b.model->physical_state_count() <= kMaxClassifiedStates;
    p.reference_modes =
        group_plane_copies(analyse_modes(*b.model, shapes ? ModeShapes::Compute : ModeShapes::Omit).mechanical);
    if (p.reference_modes.size() > static_cast<std::size_t>(o.modes))
      p.reference_modes.resize(static_cast<std::size_t>(o.modes));
  }

  p.header = {"point"};
  for (const auto& r : o.ranges) p.header.push_back(r.name);
  if (p.modes) {
    for (int m = 1; m <= o.modes; ++m) p.header.push_back("f" + std::to_string(m) + "_hz");
    for (int m = 1; m <= o.modes; ++m) p.header.push_back("zeta" + std::to_string(m));
    for (int m = 1; m <= o.modes; ++m) p.header.push_back("kind" + std::to_string(m));
  } else {
    for (const auto& m : p.metrics) p.header.push_back(m.name);
    p.header.insert(p.header.end(), {"status", "steps", "wall_seconds"});
  }
}

SweepPlan::~SweepPlan() = default;
const SweepOptions& SweepPlan::options() const { return impl_->o; }
const std::vector<std::string>& SweepPlan::header() const { return impl_->header; }
const std::vector<Metric>& SweepPlan::metrics() const { return impl_->metrics; }
const std::vector<std::string>& SweepPlan::metric_units() const { return impl_->metric_units; }
std::string SweepPlan::parameter_unit(const std::string& name) const { return impl_->spec.parameter_unit(name); }
std::size_t SweepPlan::total_points() const { return impl_->total; }
const std::vector<std::size_t>& SweepPlan::points() const { return impl_->points; }
const std::vector<double>& SweepPlan::reference_lines() const { return impl_->reference_lines; }

std::optional<SweepPoint> SweepPlan::compute(std::size_t index, const std::atomic<bool>* interrupt) const {
  const auto& p = *impl_;
  if (index >= p.total)
    throw std::out_of_range("point " + std::to_string(index) + " is outside the sweep's " + std::to_string(p.total) +
                            " points");
  SweepPoint pr;
  pr.cells.push_back(std::to_string(index));
  for (double v : grid_point(p.o.ranges, index)) pr.cells.push_back(format_double(v));
  const auto ov = p.overrides_for(index);
  if (p.modes) {
    xml::BuildOptions bo;
    bo.overrides = ov;
    bo.compile.energy_audit = false;
    bo.compile.cache = p.compile_cache;
    auto b = xml::build(p.spec, bo);
    const bool shapes = !p.reference_modes.empty() && p.reference_modes.front().basis.size() > 0;
    // One entry per mode, no neutral states; mode k is the one whose shape continues grid point 0's
    // mode k (crossing curves keep their numbers), one entry per plane pair.
    const auto md = analyse_modes(*b.model, shapes ? ModeShapes::Compute : ModeShapes::Omit).mechanical;
    const auto groups = group_plane_copies(md);
    const auto match = match_modes(p.reference_modes, groups);
    const auto n = static_cast<std::size_t>(p.o.modes);
    std::vector<const Mode*> mode(n, nullptr);
    std::vector<std::size_t> used(groups.size(), 0);  // rows of each group given to a column
    for (std::size_t k = 0; k < n && k < match.size(); ++k)
      if (match[k] != kNoMatch) mode[k] = &md[groups[match[k]].rows[used[match[k]]++]];
    // Columns past grid point 0's mode count: the other modes here, by frequency.
    for (std::size_t k = match.size(), g = 0; k < n; ++k) {
      while (g < groups.size() && used[g] > 0) ++g;
      if (g == groups.size()) break;
      mode[k] = &md[groups[g++].rows.front()];
    }
    for (const Mode* m : mode) {
      pr.y.push_back(m ? m->frequency_hz : std::nan(""));
      pr.growth.push_back(m ? growth_rate(*m) : std::nan(""));
      pr.cells.push_back(m ? format_double(m->frequency_hz) : "");
    }
    for (const Mode* m : mode) pr.cells.push_back(m ? format_double(m->damping_ratio) : "");
    for (const Mode* m : mode) pr.cells.push_back(m ? to_string(m->kind) : "");
  } else {
    RunOptions ro;
    ro.overrides = ov;
    ro.quiet = true;
    ro.energy_audit = false;  // no metric reads it (they read probe columns) and the sweep writes no energy.csv
    ro.interrupt = interrupt;
    ro.simulation.codegen = p.o.codegen;
    ro.label = "point " + std::to_string(index);
    ro.compile_cache = p.compile_cache;
    const auto rep = run_model(p.spec, ro);
    if (!rep.ok && interrupt && interrupt->load()) return std::nullopt;  // cut short by Ctrl-C: not a result
    for (const auto& n : rep.notes)
      if (n.rfind("codegen:", 0) == 0 && !p.codegen_noted.exchange(true) && !p.o.quiet)
        std::cerr << "note: " << n << "\n";
    for (const auto& m : p.metrics) {
      const double v = evaluate_metric(rep, m.expression, p.window);
      pr.y.push_back(v);
      pr.cells.push_back(cell(v));
    }
    pr.partial = !rep.ok;
    pr.cells.push_back(rep.ok ? "complete" : "partial");
    pr.cells.push_back(std::to_string(rep.stats.steps));
    pr.cells.push_back(format_double(rep.stats.wall_seconds));
  }
  return pr;
}

std::string sweep_total_comment(std::size_t total, int shard_k, int shard_n) {
  std::string s = "# drillbond sweep: total_points=" + std::to_string(total);
  if (shard_n > 1) s += " shard=" + std::to_string(shard_k) + "/" + std::to_string(shard_n);
  return s;
}

namespace {

// The sweep's CSV (sweep.csv, or sweep.shard-K-of-N.csv) and the file its rows are appended to
// as they are computed (.partial.csv), which a failed or interrupted sweep leaves behind.
struct SweepFiles {
  std::string final_path, partial_path, comment;
};

SweepFiles sweep_files(const SweepOptions& o, std::size_t total) {
  const std::string stem =
      o.shard_n > 1 ? "sweep.shard-" + std::to_string(o.shard_k) + "-of-" + std::to_string(o.shard_n) : "sweep";
  return {o.out_dir + "/" + stem + ".csv", o.out_dir + "/" + stem + ".partial.csv",
          sweep_total_comment(total, o.shard_k, o.shard_n)};
}

// -j N capped at max_sweep_threads() (with a note), 0 = one per hardware thread; never more than
// there are points.
unsigned sweep_thread_count(const SweepOptions& o, std::size_t points) {
  const unsigned threads_asked = o.threads, threads_max = max_sweep_threads();
  unsigned threads = threads_asked ? std::min(threads_asked, threads_max) : std::thread::hardware_concurrency();
  if (threads == 0) threads = 1;
  if (threads_asked > threads_max && !o.quiet)
    std::cerr << "note: -j " << threads_asked << " capped at " << threads_max
              << " threads (4 per hardware thread; more only add memory and switching)\n";
  return static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(points, 1)));
}

// What the thread pool computed: results[j] for points()[j] (empty where it did not get there).
struct ComputedPoints {
  std::vector<std::optional<SweepPoint>> results;
  std::size_t done = 0;
  std::exception_ptr error;  // the first point that threw; the others stop after their point
  unsigned threads = 1;      // the threads that ran
  double wall_seconds = 0;
};

// Computes the plan's points on `threads` threads sharing one queue; every finished row is
// appended to `partial` and flushed at once.
ComputedPoints compute_points(const SweepPlan& plan, const std::atomic<bool>* interrupt, unsigned threads,
                              StreamingCsv& partial) {
  const auto& o = plan.options();
  const auto& points = plan.points();
  ComputedPoints out;
  out.results.resize(points.size());
  out.threads = threads;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  Progress progress(o.shard_n > 1 ? "sweep " + std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n) : "sweep",
                    static_cast<double>(points.size()), o.quiet);
  const double t0 = now_seconds();
  auto worker = [&] {
    while (!stop.load() && !interrupt->load()) {
      const std::size_t j = next.fetch_add(1);
      if (j >= points.size()) break;
      std::optional<SweepPoint> r;
      try {
        r = plan.compute(points[j], interrupt);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!out.error) out.error = std::current_exception();
        stop.store(true);
        break;
      }
      if (!r) break;                           // interrupted
      const std::string row = join(r->cells);  // outside the lock: the threads share only the file
      std::lock_guard<std::mutex> lock(mu);
      partial.line(row);
      out.results[j] = std::move(r);
      progress.update(static_cast<double>(++out.done));
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    std::string thread_error;
    for (unsigned t = 0; t < threads; ++t) {
      try {
        pool.emplace_back(worker);
      } catch (const std::system_error& e) {
        // Out of threads or memory for their stacks: go on with the workers that started (they
        // share one queue), or in this thread if none did. Joining before anything else avoids
        // std::terminate from a joinable thread.
        thread_error = e.what();
        break;
      }
    }
    if (!thread_error.empty()) {
      std::cerr << "warning: could not start sweep thread " << pool.size() + 1 << " of " << threads << " ("
                << thread_error << "); continuing with " << std::max<std::size_t>(pool.size(), 1) << "\n";
      out.threads = static_cast<unsigned>(std::max<std::size_t>(pool.size(), 1));
    }
    if (pool.empty()) worker();
    for (auto& t : pool) t.join();
  }
  progress.finish();
  out.wall_seconds = now_seconds() - t0;
  return out;
}

// A sweep that stopped early: the partial file ends with a "# PARTIAL: why" line and is kept.
// Rethrows the point's error; returns kInterrupted after Ctrl-C.
int keep_partial(const ComputedPoints& computed, std::size_t points, StreamingCsv& partial) {
  std::string why = "interrupted";
  if (computed.error) {
    try {
      std::rethrow_exception(computed.error);
    } catch (const std::exception& e) {
      why = e.what();
    } catch (...) {
      why = "unknown error";
    }
  }
  partial.abandon(why + " (" + std::to_string(computed.done) + " of " + std::to_string(points) + " points)");
  std::cerr << "sweep stopped after " << computed.done << " of " << points
            << " points; rows so far: " << partial.partial_path() << "\n";
  if (computed.error) std::rethrow_exception(computed.error);
  return kInterrupted;
}

// The complete sweep CSV in point order (the partial file has completion order), written
// atomically; then the partial file is removed.
void write_sweep_csv(const SweepFiles& files, const std::vector<std::string>& header,
                     const std::vector<std::optional<SweepPoint>>& results, StreamingCsv& partial) {
  std::string text = files.comment + "\n" + join(header) + "\n";
  for (const auto& r : results) text += join(r->cells) + "\n";
  write_file_atomic(files.final_path, text);
  partial.discard();
}

// The plots of a one-range sweep: their files and the renderer's warnings.
struct SweepPlots {
  std::vector<std::string> files, warnings;
  void keep(const plot::WriteResult& w) {
    files.insert(files.end(), w.files.begin(), w.files.end());
    warnings.insert(warnings.end(), w.warnings.begin(), w.warnings.end());
  }
};

bool any_finite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

// The swept parameter's axis label, naming the dashed reference lines (the plots draw them
// unlabelled).
std::string swept_axis_label(const SweepPlan& plan) {
  const auto& o = plan.options();
  const auto& r = o.ranges.front();
  const auto& reference_lines = plan.reference_lines();
  std::string xl = with_unit(r.name, plan.parameter_unit(r.name));
  for (std::size_t k = 0; k < reference_lines.size(); ++k) {
    const std::string unit = plan.parameter_unit(o.vlines[k]);
    xl += (k ? ", " : "; dashed: ") + o.vlines[k] + " = " + format_number(reference_lines[k]) +
          (unit.empty() ? "" : " " + unit);
  }
  return xl;
}

// Series k of the computed points against the swept values x.
plot::Series sweep_series(const std::vector<double>& x, const std::vector<std::optional<SweepPoint>>& results,
                          std::size_t k) {
  plot::Series s;
  s.x = x;
  for (const auto& p : results) s.y.push_back(p->y[k]);
  s.style = plot::Series::Style::LinePoints;
  return s;
}

// Oscillatory modes as frequencies; a mode past buckling has no frequency, only a real exponent,
// so it leaves the frequency panel and is drawn as its growth rate below.
void plot_modes_sweep(const SweepPlan& plan, const std::vector<double>& x,
                      const std::vector<std::optional<SweepPoint>>& results, SweepPlots& out) {
  const auto& o = plan.options();
  const auto& r = o.ranges.front();
  const auto& reference_lines = plan.reference_lines();
  plot::Figure f;
  f.title = "Natural frequencies vs " + r.name;
  f.x_label = swept_axis_label(plan);
  f.y_label = "frequency [Hz]";
  f.vertical_lines = reference_lines;
  plot::Figure g = f;
  g.title = "Unstable modes: growth rate s₁ (amplitude ∝ exp(s₁ t)) vs " + r.name;
  g.y_label = "growth rate s₁ [1/s]";
  for (std::size_t k = 0; k < static_cast<std::size_t>(o.modes); ++k) {
    auto s = sweep_series(x, results, k);
    s.label = "mode " + std::to_string(k + 1);
    plot::Series u = s;
    u.label += " (unstable)";
    u.style = plot::Series::Style::Points;
    for (std::size_t j = 0; j < results.size(); ++j) {
      u.y[j] = results[j]->growth[k];
      if (std::isfinite(u.y[j])) s.y[j] = std::nan("");
    }
    if (any_finite(s.y)) f.series.push_back(std::move(s));
    if (any_finite(u.y)) g.series.push_back(std::move(u));
  }
  if (g.series.empty()) {
    if (!f.series.empty()) out.keep(plot::write_figure(f, o.out_dir + "/sweep_frequencies"));
    return;
  }
  if (g.series.size() == 1) g.title = g.series.front().label + ": growth rate s₁ (amplitude ∝ exp(s₁ t))";
  double top = 0;
  for (const auto& u : g.series)
    for (double v : u.y)
      if (std::isfinite(v)) top = std::max(top, v);
  g.y_range = std::make_pair(0.0, top > 0 ? 1.05 * top : 1.0);  // from zero: the exponent is born at the buckling load
  // Same x axis in both panels, so the buckling load lines up.
  double lo = x.front(), hi = x.front();
  for (double v : x) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  for (double v : reference_lines) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (hi > lo) f.x_range = g.x_range = std::make_pair(lo - 0.02 * (hi - lo), hi + 0.02 * (hi - lo));
  plot::MultiPanel m{"Modes vs " + r.name, {f, g}, 1};
  out.keep(plot::write_panels(m, o.out_dir + "/sweep_frequencies"));
}

// One figure per metric, and every metric in one figure stacked over the shared swept axis.
void plot_metrics_sweep(const SweepPlan& plan, const std::vector<double>& x,
                        const std::vector<std::optional<SweepPoint>>& results, SweepPlots& out) {
  const auto& o = plan.options();
  const auto& r = o.ranges.front();
  const auto& metrics = plan.metrics();
  plot::MultiPanel all{"Metrics vs " + r.name, {}, 1};
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    plot::Figure f;
    f.title = metrics[k].name + " vs " + r.name + (o.from ? " [t ≥ " + format_double(*o.from) + " s]" : "");
    f.x_label = swept_axis_label(plan);
    f.y_label = with_unit(metrics[k].name, plan.metric_units()[k]);
    f.vertical_lines = plan.reference_lines();
    auto s = sweep_series(x, results, k);
    s.label = metrics[k].name;
    if (!any_finite(s.y)) continue;
    f.series.push_back(std::move(s));
    out.keep(plot::write_figure(f, o.out_dir + "/sweep_" + metrics[k].name));
    all.panels.push_back(std::move(f));
  }
  if (all.panels.size() > 1) out.keep(plot::write_panels(all, o.out_dir + "/sweep_metrics"));
}

}  // namespace

int run_sweep(const SweepOptions& o) {
  const SweepPlan plan(o);
  const std::atomic<bool>* interrupt = o.interrupt ? o.interrupt : &interrupt_flag();
  const auto& points = plan.points();
  const bool sharded = o.shard_n > 1;
  const auto files = sweep_files(o, plan.total_points());

  std::filesystem::create_directories(o.out_dir);
  StreamingCsv partial(files.final_path, files.partial_path, {files.comment, join(plan.header())});

  const auto computed = compute_points(plan, interrupt, sweep_thread_count(o, points.size()), partial);
  if (computed.error || computed.done < points.size()) return keep_partial(computed, points.size(), partial);
  write_sweep_csv(files, plan.header(), computed.results, partial);

  SweepPlots plots;
  plots.files.push_back(files.final_path);
  if (o.plots && !sharded && o.ranges.size() == 1 && !points.empty()) {
    std::vector<double> x;
    for (const auto point : points) x.push_back(grid_point(o.ranges, point)[0]);
    if (o.analysis == "modes") plot_modes_sweep(plan, x, computed.results, plots);
    else plot_metrics_sweep(plan, x, computed.results, plots);
  } else if (o.plots && !sharded && o.ranges.size() == 2 && o.analysis != "modes" && !points.empty()) {
    plot_sweep_heat_maps(plan, computed.results, plots.files, plots.warnings);
  }
  if (!o.quiet) {
    std::cout << "sweep (" << o.analysis << "): " << points.size() << " points";
    if (sharded) std::cout << " (shard " << o.shard_k << "/" << o.shard_n << " of " << plan.total_points() << ")";
    std::cout << ", " << computed.threads << " thread" << (computed.threads == 1 ? "" : "s") << ", "
              << computed.wall_seconds << " s\n";
    for (const auto& f : plots.files) std::cout << "  " << f << "\n";
  }
  const auto n_partial = std::count_if(computed.results.begin(), computed.results.end(),
                                       [](const std::optional<SweepPoint>& r) { return r->partial; });
  if (n_partial)
    std::cerr << "warning: " << n_partial << " of " << points.size() << " points stopped early (status partial)\n";
  for (const auto& w : plots.warnings) std::cerr << "warning: " << w << "\n";
  return kOk;
}

namespace {

// A cell of a sweep row: `status` and `kindN` columns hold words, every other column a number
// (or nothing: a mode the model lacks, a metric over no samples).
bool valid_sweep_cell(const std::string& column, const std::string& cell) {
  if (column == "status") return cell == "complete" || cell == "partial";
  if (column.rfind("kind", 0) == 0 && column.size() > 4 &&
      column.find_first_not_of("0123456789", 4) == std::string::npos)
    return cell.empty() || cell == "oscillatory" || cell == "overdamped" || cell == "unstable" || cell == "neutral";
  if (cell.empty()) return true;
  char* end = nullptr;
  std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

}  // namespace

std::size_t merge_sweep_files(const std::vector<std::string>& files, const std::string& out,
                              std::vector<std::string>* warnings) {
  if (files.empty()) throw std::runtime_error("merge: no input files");
  std::string header;
  std::string header_file;
  std::vector<std::string> columns;
  std::map<long, std::pair<std::string, std::string>> rows;  // point -> (line, file)
  std::optional<long> total;                                 // from the files' "# drillbond sweep: total_points=P" line
  std::string total_file;
  const std::string total_key = "# drillbond sweep: total_points=";
  for (const auto& f : files) {
    std::ifstream in(f);
    throw_if_cancelled("merge reading");  // opening a FIFO without a writer returns on a signal
    if (!in) throw std::runtime_error("cannot read " + f);
    std::string line, h;
    bool have_header = false;
    long line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      // getline stops at the end of the file without a newline only on a cut-off last line.
      const bool unterminated = in.eof();
      if (line_no % 4096 == 0) throw_if_cancelled("merge reading");
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::string where = f + ":" + std::to_string(line_no) + ": ";
      if (unterminated && !line.empty() && line[0] != '#')
        throw std::runtime_error(where + "the last line has no newline: the file was cut off (a truncated row)");
      if (line.rfind(total_key, 0) == 0) {
        const std::string n = line.substr(total_key.size(), line.find(' ', total_key.size()) - total_key.size());
        long t = 0;
        if (!parse_integer(n, t) || t < 0 || t > static_cast<long>(kMaxGridPoints))
          throw std::runtime_error(f + ":" + std::to_string(line_no) + ": bad total_points '" + n + "'");
        if (total && *total != t)
          throw std::runtime_error(f + " is from a sweep of " + std::to_string(t) + " points, " + total_file +
                                   " from one of " + std::to_string(*total) + " points");
        total = t;
        total_file = f;
        continue;
      }
      if (line.empty() || line[0] == '#') continue;
      if (!have_header) {
        have_header = true;
        h = line;
        if (split(h).front() != "point")
          throw std::runtime_error(f + ": the first column is not 'point' (not a sweep file?)");
        if (header_file.empty()) {
          header = h;
          header_file = f;
          columns = split(h);
        } else if (h != header)
          throw std::runtime_error("header of " + f + " differs from the header of " + header_file + ":\n  " + h +
                                   "\n  " + header);
        continue;
      }
      const auto cells = split(line);
      if (cells.size() != columns.size())
        throw std::runtime_error(where + "the row has " + std::to_string(cells.size()) + " cells, the header " +
                                 std::to_string(columns.size()) + " (a truncated or damaged row)");
      long p = 0;
      if (!parse_integer(cells.front(), p) || p < 0 || p >= static_cast<long>(kMaxGridPoints))
        throw std::runtime_error(where + "the point column '" + cells.front() +
                                 "' is not a point number of a sweep grid (an integer from 0 to " +
                                 std::to_string(kMaxGridPoints - 1) + ")");
      for (std::size_t k = 1; k < cells.size(); ++k)
        if (!valid_sweep_cell(columns[k], cells[k]))
          throw std::runtime_error(where + "column '" + columns[k] + "' holds '" + cells[k] + "', not " +
                                   (columns[k] == "status"             ? "complete or partial"
                                    : columns[k].rfind("kind", 0) == 0 ? "a mode kind"
                                                                       : "a number"));
      if (total && p >= *total)
        throw std::runtime_error(where + "point " + std::to_string(p) + " is outside the sweep's " +
                                 std::to_string(*total) + " points");
      const auto [it, inserted] = rows.emplace(p, std::make_pair(line, f));
      if (!inserted)
        throw std::runtime_error("point " + std::to_string(p) + " appears twice: in " + it->second.second + " and in " +
                                 f);
    }
    throw_if_cancelled("merge reading");  // a read cut short by a signal ends the loop like EOF
    if (!have_header) throw std::runtime_error(f + ": empty file (no header)");
  }
  // With the total recorded, every point of 0..P-1 no file has is missing; without it (files
  // from before the record), only the gaps below the largest point can be seen.
  std::string text = total ? sweep_total_comment(static_cast<std::size_t>(*total)) + "\n" : std::string();
  text += header + "\n";
  // Gaps are counted, and only the first 20 listed: a gap can be millions of points long.
  std::vector<long> missing;
  long missing_count = 0, expect = 0;
  auto gap_to = [&](long end) {
    missing_count += end - expect;
    for (long k = expect; k < end && missing.size() < 20; ++k) missing.push_back(k);
  };
  for (const auto& [p, v] : rows) {
    gap_to(p);
    expect = p + 1;
    text += v.first + "\n";
  }
  if (total) gap_to(*total);
  if (missing_count > 0) {
    std::string list;
    for (std::size_t k = 0; k < missing.size(); ++k) list += (k ? ", " : "") + std::to_string(missing[k]);
    if (missing_count > static_cast<long>(missing.size())) list += ", ...";
    const std::string w =
        total ? std::to_string(missing_count) + " of " + std::to_string(*total) + " points missing: " + list
              : std::to_string(missing_count) + " point" + (missing_count == 1 ? "" : "s") + " missing between 0 and " +
                    std::to_string(rows.empty() ? 0 : rows.rbegin()->first) +
                    " (the files do not record the sweep's size): " + list;
    if (warnings) warnings->push_back(w);
    else std::cerr << "warning: " << w << "\n";
  }
  write_file_atomic(out, text);
  return rows.size();
}

}  // namespace drillbond::app
