#include "app/sweep.h"
#include "app/mechanical_modes.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "app/commands.h"
#include "app/output.h"
#include "app/progress.h"
#include "app/run.h"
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
    if (c == ',') { out.push_back(cur); cur.clear(); }
    else if (c != '\r') cur += c;
  }
  out.push_back(cur);
  return out;
}

const std::vector<std::string>& metric_functions() {
  static const std::vector<std::string> f{"max_abs", "max", "min", "rms", "final", "mean", "count_rising"};
  return f;
}

// The unit attribute of a top-level <parameter name="...">, or "".
std::string parameter_unit(const xml::ModelSpec& spec, const std::string& name) {
  for (const auto& c : spec.root.children) {
    if (c.tag != "parameter") continue;
    const auto n = c.attributes.find("name");
    if (n == c.attributes.end() || n->second.value != name) continue;
    const auto u = c.attributes.find("unit");
    return u == c.attributes.end() ? std::string() : u->second.value;
  }
  return {};
}

std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

struct PointResult {
  std::vector<std::string> cells;  // the CSV row
  std::vector<double> y;           // frequencies (modes) or metric values (simulate), for the plots
  bool partial = false;
};

}  // namespace

std::vector<double> SweepRange::values() const {
  std::vector<double> v(static_cast<std::size_t>(std::max(count, 1L)));
  if (count <= 1) { v[0] = start; return v; }
  for (long i = 0; i < count; ++i)
    v[static_cast<std::size_t>(i)] = i == count - 1 ? stop : start + (stop - start) * static_cast<double>(i) / static_cast<double>(count - 1);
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
  if (r.count > 10000000) return "range '" + text + "': COUNT is too large";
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
  const auto open = text.find('(');
  if (eq == std::string::npos || eq == 0 || open == std::string::npos || open < eq || text.back() != ')' ||
      open == eq + 1 || open + 2 >= text.size())
    return "expected NAME=FUNCTION(column) (e.g. peak_force=max_abs(F_c)), got '" + text + "'";
  const std::string fn = text.substr(eq + 1, open - eq - 1);
  const auto& fs = metric_functions();
  if (std::find(fs.begin(), fs.end(), fn) == fs.end()) {
    std::string list;
    for (const auto& f : fs) list += (list.empty() ? "" : ", ") + f;
    return "metric '" + text + "': unknown function '" + fn + "' (" + list + ")";
  }
  name = text.substr(0, eq);
  expression = text.substr(eq + 1);
  return {};
}

std::size_t grid_size(const std::vector<SweepRange>& ranges) {
  std::size_t n = 1;
  for (const auto& r : ranges) n *= static_cast<std::size_t>(r.count);
  return n;
}

std::vector<double> grid_point(const std::vector<SweepRange>& ranges, std::size_t index) {
  std::vector<double> v(ranges.size());
  for (std::size_t r = ranges.size(); r-- > 0;) {
    const auto c = static_cast<std::size_t>(ranges[r].count);
    const std::size_t i = index % c;
    index /= c;
    if (ranges[r].count <= 1) v[r] = ranges[r].start;
    else if (i == c - 1) v[r] = ranges[r].stop;
    else v[r] = ranges[r].start + (ranges[r].stop - ranges[r].start) * static_cast<double>(i) / static_cast<double>(c - 1);
  }
  return v;
}

int run_sweep(const SweepOptions& o) {
  if (o.ranges.empty()) throw CLI::ValidationError("--range", "at least one --range is required");
  {
    std::map<std::string, int> seen;
    for (const auto& r : o.ranges)
      if (++seen[r.name] > 1) throw CLI::ValidationError("--range", "parameter '" + r.name + "' is swept twice");
  }
  const bool modes = o.analysis == "modes";
  if (!modes && o.analysis != "simulate")
    throw CLI::ValidationError("--analysis", "expected modes or simulate, got '" + o.analysis + "'");
  if (modes && !o.metrics.empty()) throw CLI::ValidationError("--metric", "--metric goes with --analysis simulate");
  if (o.modes < 1) throw CLI::ValidationError("--modes", "must be at least 1");

  const auto spec = xml::parse_file(o.model);
  const auto base = parse_sets(o.sets);
  const std::size_t total = grid_size(o.ranges);
  std::vector<std::size_t> points;
  for (std::size_t i = static_cast<std::size_t>(o.shard_k - 1); i < total; i += static_cast<std::size_t>(o.shard_n)) points.push_back(i);
  const bool sharded = o.shard_n > 1;
  const std::string stem = sharded ? "sweep.shard-" + std::to_string(o.shard_k) + "-of-" + std::to_string(o.shard_n) : "sweep";

  auto overrides_for = [&](std::size_t index) {
    auto ov = base;
    const auto v = grid_point(o.ranges, index);
    for (std::size_t r = 0; r < o.ranges.size(); ++r) ov[o.ranges[r].name] = v[r];
    return ov;
  };

  // Build the first point here: unknown parameters and bad models fail before any thread starts,
  // and the probe names and units are known for the header.
  std::vector<Metric> metrics = o.metrics;
  std::vector<std::string> metric_units;
  {
    xml::BuildOptions bo;
    bo.overrides = overrides_for(points.empty() ? 0 : points.front());
    const auto b = xml::build(spec, bo);
    std::vector<std::string> cols{"time"}, units{"s"};
    cols.insert(cols.end(), b.probe_names.begin(), b.probe_names.end());
    units.insert(units.end(), b.probe_units.begin(), b.probe_units.end());
    if (!modes) {
      if (metrics.empty())
        for (const auto& p : b.probe_names) metrics.push_back({"max_abs_" + p, "max_abs(" + p + ")"});
      if (metrics.empty()) throw ModelError({spec.file, 0}, "the model has no probes, so a simulate sweep has nothing to measure");
      for (const auto& m : metrics) {
        const auto open = m.expression.find('(');
        const std::string fn = m.expression.substr(0, open);
        const std::string col = m.expression.substr(open + 1, m.expression.size() - open - 2);
        const auto it = std::find(cols.begin(), cols.end(), col);
        if (it == cols.end()) {
          std::string list;
          for (const auto& c : cols) list += (list.empty() ? "" : ", ") + c;
          throw CLI::ValidationError("--metric", "metric '" + m.name + "=" + m.expression + "': no column '" + col +
                                                     "' (columns: " + list + ")");
        }
        metric_units.push_back(fn == "count_rising" ? "" : units[static_cast<std::size_t>(it - cols.begin())]);
      }
    }
  }

  std::vector<std::string> header{"point"};
  for (const auto& r : o.ranges) header.push_back(r.name);
  if (modes) {
    for (int m = 1; m <= o.modes; ++m) header.push_back("f" + std::to_string(m) + "_hz");
    for (int m = 1; m <= o.modes; ++m) header.push_back("zeta" + std::to_string(m));
    for (int m = 1; m <= o.modes; ++m) header.push_back("kind" + std::to_string(m));
  } else {
    for (const auto& m : metrics) header.push_back(m.name);
    header.insert(header.end(), {"status", "steps", "wall_seconds"});
  }

  auto compute = [&](std::size_t index) -> std::optional<PointResult> {
    PointResult pr;
    pr.cells.push_back(std::to_string(index));
    for (double v : grid_point(o.ranges, index)) pr.cells.push_back(format_double(v));
    const auto ov = overrides_for(index);
    if (modes) {
      xml::BuildOptions bo;
      bo.overrides = ov;
      bo.compile.energy_audit = false;
      auto b = xml::build(spec, bo);
      auto& m = *b.model;
      Eigen::VectorXd x0(static_cast<Eigen::Index>(m.state_size()));
      m.initial_state(x0.data());
      const auto lin = linearize(m, 0.0, x0);
      const auto md = mechanical_modes(modes_from_matrix(lin.A));  // one entry per mode, no neutral states
      const auto n = static_cast<std::size_t>(o.modes);
      for (std::size_t k = 0; k < n; ++k) {
        pr.y.push_back(k < md.size() ? md[k].frequency_hz : std::nan(""));
        pr.cells.push_back(k < md.size() ? format_double(md[k].frequency_hz) : "");
      }
      for (std::size_t k = 0; k < n; ++k) pr.cells.push_back(k < md.size() ? format_double(md[k].damping_ratio) : "");
      for (std::size_t k = 0; k < n; ++k) pr.cells.push_back(k < md.size() ? to_string(md[k].kind) : "");
    } else {
      RunOptions ro;
      ro.overrides = ov;
      ro.quiet = true;
      ro.interrupt = &interrupt_flag();
      ro.label = "point " + std::to_string(index);
      const auto rep = run_model(spec, ro);
      if (!rep.ok && interrupt_flag().load()) return std::nullopt;  // cut short by Ctrl-C: not a result
      for (const auto& m : metrics) {
        const double v = evaluate_metric(rep, m.expression);
        pr.y.push_back(v);
        pr.cells.push_back(cell(v));
      }
      pr.partial = !rep.ok;
      pr.cells.push_back(rep.ok ? "complete" : "partial");
      pr.cells.push_back(std::to_string(rep.stats.steps));
      pr.cells.push_back(format_double(rep.stats.wall_seconds));
    }
    return pr;
  };

  std::filesystem::create_directories(o.out_dir);
  const std::string final_path = o.out_dir + "/" + stem + ".csv";
  const std::string partial_path = o.out_dir + "/" + stem + ".partial.csv";
  std::ofstream partial(partial_path, std::ios::trunc);
  if (!partial) throw std::runtime_error("cannot write " + partial_path);
  partial << join(header) << "\n" << std::flush;

  const unsigned threads_asked = o.threads, threads_max = max_sweep_threads();
  unsigned threads = threads_asked ? std::min(threads_asked, threads_max) : std::thread::hardware_concurrency();
  if (threads == 0) threads = 1;
  if (threads_asked > threads_max && !o.quiet)
    std::cerr << "note: -j " << threads_asked << " capped at " << threads_max
              << " threads (4 per hardware thread; more only add memory and switching)\n";
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(points.size(), 1)));

  std::vector<std::optional<PointResult>> results(points.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::exception_ptr error;
  std::size_t done = 0;
  Progress progress(sharded ? "sweep " + std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n) : "sweep",
                    static_cast<double>(points.size()), o.quiet);
  const double t0 = now_seconds();
  auto worker = [&] {
    while (!stop.load() && !interrupt_flag().load()) {
      const std::size_t j = next.fetch_add(1);
      if (j >= points.size()) break;
      std::optional<PointResult> r;
      try {
        r = compute(points[j]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        stop.store(true);
        break;
      }
      if (!r) break;  // interrupted
      std::lock_guard<std::mutex> lock(mu);
      partial << join(r->cells) << "\n" << std::flush;
      results[j] = std::move(r);
      progress.update(static_cast<double>(++done));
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
      threads = static_cast<unsigned>(std::max<std::size_t>(pool.size(), 1));
    }
    if (pool.empty()) worker();
    for (auto& t : pool) t.join();
  }
  progress.finish();
  const double wall = now_seconds() - t0;

  if (error || done < points.size()) {
    std::string why = "interrupted";
    if (error) {
      try { std::rethrow_exception(error); } catch (const std::exception& e) { why = e.what(); } catch (...) { why = "unknown error"; }
    }
    std::replace(why.begin(), why.end(), '\n', ' ');
    partial << "# PARTIAL: " << why << " (" << done << " of " << points.size() << " points)\n";
    partial.close();
    std::cerr << "sweep stopped after " << done << " of " << points.size() << " points; rows so far: " << partial_path << "\n";
    if (error) std::rethrow_exception(error);
    return kInterrupted;
  }
  partial.close();

  std::string text = join(header) + "\n";
  std::size_t n_partial = 0;
  for (const auto& r : results) {
    text += join(r->cells) + "\n";
    if (r->partial) ++n_partial;
  }
  write_file_atomic(final_path, text);
  std::error_code ec;
  std::filesystem::remove(partial_path, ec);

  std::vector<std::string> files{final_path}, warnings;
  if (o.plots && !sharded && o.ranges.size() == 1 && !points.empty()) {
    const auto& r = o.ranges.front();
    std::vector<double> x;
    for (std::size_t j = 0; j < points.size(); ++j) x.push_back(grid_point(o.ranges, points[j])[0]);
    const std::string xl = with_unit(r.name, parameter_unit(spec, r.name));
    auto series_of = [&](std::size_t k) {
      plot::Series s;
      s.x = x;
      for (const auto& p : results) s.y.push_back(p->y[k]);
      s.style = plot::Series::Style::LinePoints;
      return s;
    };
    auto any_finite = [](const std::vector<double>& v) { return std::any_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); }); };
    if (modes) {
      plot::Figure f;
      f.title = "Natural frequencies vs " + r.name;
      f.x_label = xl;
      f.y_label = "frequency [Hz]";
      for (std::size_t k = 0; k < static_cast<std::size_t>(o.modes); ++k) {
        auto s = series_of(k);
        s.label = "mode " + std::to_string(k + 1);
        if (any_finite(s.y)) f.series.push_back(std::move(s));
      }
      if (!f.series.empty()) {
        auto w = plot::write_figure(f, o.out_dir + "/sweep_frequencies");
        files.insert(files.end(), w.files.begin(), w.files.end());
        warnings.insert(warnings.end(), w.warnings.begin(), w.warnings.end());
      }
    } else {
      for (std::size_t k = 0; k < metrics.size(); ++k) {
        plot::Figure f;
        f.title = metrics[k].name + " vs " + r.name;
        f.x_label = xl;
        f.y_label = with_unit(metrics[k].name, metric_units[k]);
        auto s = series_of(k);
        s.label = metrics[k].name;
        if (!any_finite(s.y)) continue;
        f.series.push_back(std::move(s));
        auto w = plot::write_figure(f, o.out_dir + "/sweep_" + metrics[k].name);
        files.insert(files.end(), w.files.begin(), w.files.end());
        warnings.insert(warnings.end(), w.warnings.begin(), w.warnings.end());
      }
    }
  }
  if (!o.quiet) {
    std::cout << "sweep (" << o.analysis << "): " << points.size() << " points";
    if (sharded) std::cout << " (shard " << o.shard_k << "/" << o.shard_n << " of " << total << ")";
    std::cout << ", " << threads << " thread" << (threads == 1 ? "" : "s") << ", " << wall << " s\n";
    for (const auto& f : files) std::cout << "  " << f << "\n";
  }
  if (n_partial)
    std::cerr << "warning: " << n_partial << " of " << points.size() << " points stopped early (status partial)\n";
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  return kOk;
}

std::size_t merge_sweep_files(const std::vector<std::string>& files, const std::string& out, std::vector<std::string>* warnings) {
  if (files.empty()) throw std::runtime_error("merge: no input files");
  std::string header;
  std::string header_file;
  std::map<long, std::pair<std::string, std::string>> rows;  // point -> (line, file)
  for (const auto& f : files) {
    std::ifstream in(f);
    throw_if_cancelled("merge reading");  // opening a FIFO without a writer returns on a signal
    if (!in) throw std::runtime_error("cannot read " + f);
    std::string line, h;
    bool have_header = false;
    long line_no = 0;
    while (std::getline(in, line)) {
      if (++line_no % 4096 == 0) throw_if_cancelled("merge reading");
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      if (!have_header) {
        have_header = true;
        h = line;
        if (split(h).front() != "point") throw std::runtime_error(f + ": the first column is not 'point' (not a sweep file?)");
        if (header_file.empty()) { header = h; header_file = f; }
        else if (h != header)
          throw std::runtime_error("header of " + f + " differs from the header of " + header_file + ":\n  " + h + "\n  " + header);
        continue;
      }
      long p = 0;
      if (!parse_integer(split(line).front(), p) || p < 0)
        throw std::runtime_error(f + ":" + std::to_string(line_no) + ": the point column is not a non-negative integer");
      const auto [it, inserted] = rows.emplace(p, std::make_pair(line, f));
      if (!inserted)
        throw std::runtime_error("point " + std::to_string(p) + " appears twice: in " + it->second.second + " and in " + f);
    }
    throw_if_cancelled("merge reading");  // a read cut short by a signal ends the loop like EOF
    if (!have_header) throw std::runtime_error(f + ": empty file (no header)");
  }
  std::string text = header + "\n";
  std::vector<long> missing;
  long expect = 0;
  for (const auto& [p, v] : rows) {
    for (; expect < p; ++expect) missing.push_back(expect);
    expect = p + 1;
    text += v.first + "\n";
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 20; ++k) list += (k ? ", " : "") + std::to_string(missing[k]);
    if (missing.size() > 20) list += ", ...";
    const std::string w = std::to_string(missing.size()) + " point" + (missing.size() == 1 ? "" : "s") +
                          " missing between 0 and " + std::to_string(rows.rbegin()->first) + ": " + list;
    if (warnings) warnings->push_back(w);
    else std::cerr << "warning: " << w << "\n";
  }
  write_file_atomic(out, text);
  return rows.size();
}

}  // namespace drillbond::app
