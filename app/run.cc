#include "app/run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "app/output.h"
#include "app/progress.h"

namespace drillbond::app {

namespace {
std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') { o += "\\n"; continue; }
    o += c;
  }
  return o;
}
std::string json_number(double v) { return std::isfinite(v) ? format_double(v) : "null"; }
}  // namespace

RunReport run_model(const xml::ModelSpec& spec, const RunOptions& opt) {
  RunReport rep;
  xml::BuildOptions bo;
  bo.overrides = opt.overrides;
  auto built = xml::build(spec, bo);
  auto& model = *built.model;
  rep.notes = built.notes;
  rep.parameters = built.parameters;
  auto sim = built.simulation;
  if (opt.t_end) sim.t_end = *opt.t_end;
  if (opt.dt_out) sim.dt_out = *opt.dt_out;
  if (opt.accuracy) sim.accuracy = *opt.accuracy;
  if (opt.max_step) sim.max_step = *opt.max_step;
  if (opt.integrator) sim.integrator = *opt.integrator;
  if (opt.events) sim.localize_events = *opt.events;
  rep.simulation = sim;

  IntegratorSettings is;
  is.method = sim.integrator;
  is.accuracy = sim.accuracy;
  is.max_step = sim.max_step;
  is.localize_events = sim.localize_events;
  is.t_end = sim.t_end;
  is.dt_out = sim.dt_out;
  // Bad settings come from <simulation> (or the command line): point at the element when known, and
  // refuse them before any output file is created.
  const auto settings_error = [&spec](const std::invalid_argument& e) {
    SourceLocation where{spec.file, 0};
    for (const auto& c : spec.root.children)
      if (c.tag == "simulation") where = c.where;
    return ModelError(where, e.what());
  };
  try {
    validate_settings(is);
  } catch (const std::invalid_argument& e) {
    throw settings_error(e);
  }

  rep.header.push_back("time");
  rep.units.push_back("s");
  for (std::size_t k = 0; k < built.probe_names.size(); ++k) {
    rep.header.push_back(built.probe_names[k]);
    rep.units.push_back(built.probe_units[k]);
  }
  rep.columns.assign(rep.header.size(), {});
  {
    // Every output row is kept in memory (plots, sweep metrics): reserve it all now, so a run that
    // cannot fit fails at t = 0 with its size named, not hours later as a bare bad_alloc (and no
    // vector doubles past its final size). Untouched reserved pages cost no physical memory.
    const double rows = static_cast<double>(output_interval_count(is)) + 1;
    const double bytes = rows * static_cast<double>(rep.header.size()) * sizeof(double);
    try {
      for (auto& c : rep.columns) c.reserve(static_cast<std::size_t>(rows));
    } catch (const std::bad_alloc&) {
      throw OutOfMemory("out of memory: the run keeps " + format_double(rows) + " output rows x " +
                        std::to_string(rep.header.size()) + " columns in memory (" + format_double(bytes / 1e9) +
                        " GB) and that cannot be allocated; increase dt_out or shorten t_end");
    } catch (const std::length_error&) {
      throw OutOfMemory("out of memory: " + format_double(rows) + " output rows cannot be held in memory");
    }
  }
  const std::size_t np = model.probe_count();
  std::vector<double> row(np + 1), erow(6);

  std::unique_ptr<StreamingCsv> results, energy;
  if (!opt.out_dir.empty()) {
    std::filesystem::create_directories(opt.out_dir);
    results = std::make_unique<StreamingCsv>(opt.out_dir + "/results.csv", rep.header);
    energy = std::make_unique<StreamingCsv>(opt.out_dir + "/energy.csv",
                                            std::vector<std::string>{"time", "stored", "supplied", "dissipated", "residual",
                                                                     "relative_residual"});
  }
  Progress progress(opt.label, sim.t_end, opt.quiet);
  double scale = 0.0;
  {
    std::vector<double> x0(model.state_size());
    model.initial_state(x0.data());
    scale = std::fabs(model.stored_energy(0.0, x0.data()));
  }
  const auto observer = [&](double t, const double* x) {
    row[0] = t;
    model.sample_outputs(t, x, row.data() + 1);
    for (std::size_t k = 0; k <= np; ++k) rep.columns[k].push_back(row[k]);
    if (results) results->row(row.data(), row.size());
    const auto a = model.energy_audit(t, x);
    scale = std::max({scale, std::fabs(a.stored), std::fabs(a.supplied), std::fabs(a.dissipated)});
    const double rel = scale > 0 ? std::fabs(a.residual) / scale : 0.0;
    rep.max_relative_residual = std::max(rep.max_relative_residual, rel);
    rep.final_residual = a.residual;
    if (energy) {
      erow = {t, a.stored, a.supplied, a.dissipated, a.residual, rel};
      energy->row(erow.data(), erow.size());
    }
    progress.update(t);
    return true;
  };
  RunOutcome out;
  try {
    out = integrate(model, is, observer, opt.interrupt);
  } catch (const std::invalid_argument& e) {
    throw settings_error(e);
  }
  progress.finish();
  rep.stats = out.stats;
  rep.ok = out.reason == StopReason::Completed;
  rep.message = out.message;
  if (results) {
    if (rep.ok) { results->commit(); energy->commit(); }
    else { results->abandon(out.message); energy->abandon(out.message); }
    std::ostringstream js;
    js << "{\n  \"model\": \"" << json_escape(spec.name) << "\",\n  \"status\": \"" << (rep.ok ? "complete" : "partial")
       << "\",\n  \"stop_reason\": \"" << to_string(out.reason) << "\",\n  \"message\": \"" << json_escape(out.message)
       << "\",\n  \"t_stop\": " << json_number(out.t_stop) << ",\n  \"integrator\": \"" << json_escape(is.method)
       << "\",\n  \"accuracy\": " << json_number(is.accuracy) << ",\n  \"events_localized\": " << (is.localize_events ? "true" : "false")
       << ",\n  \"steps\": " << out.stats.steps << ",\n  \"rhs_evaluations\": " << out.stats.rhs_evaluations
       << ",\n  \"failed_steps\": " << out.stats.failed_steps << ",\n  \"events\": " << out.stats.events
       << ",\n  \"wall_seconds\": " << json_number(out.stats.wall_seconds)
       << ",\n  \"energy_max_relative_residual\": " << json_number(rep.max_relative_residual) << ",\n  \"parameters\": {";
    bool first = true;
    for (const auto& [k, v] : built.parameters) { js << (first ? "" : ",") << "\n    \"" << json_escape(k) << "\": " << json_number(v); first = false; }
    js << "\n  },\n  \"notes\": [";
    first = true;
    for (const auto& n : rep.notes) { js << (first ? "" : ",") << "\n    \"" << json_escape(n) << "\""; first = false; }
    js << "\n  ],\n  \"columns\": [";
    for (std::size_t k = 0; k < rep.header.size(); ++k)
      js << (k ? ", " : "") << "{\"name\": \"" << json_escape(rep.header[k]) << "\", \"unit\": \"" << json_escape(rep.units[k]) << "\"}";
    js << "]\n}\n";
    write_file_atomic(opt.out_dir + (rep.ok ? "/run.json" : "/run.partial.json"), js.str());
  }
  return rep;
}

double evaluate_metric(const RunReport& run, const std::string& expr) {
  const auto open = expr.find('('), close = expr.rfind(')');
  if (open == std::string::npos || close != expr.size() - 1)
    throw std::invalid_argument("metric '" + expr + "' is not of the form function(column)");
  const std::string fn = expr.substr(0, open), col = expr.substr(open + 1, close - open - 1);
  const auto it = std::find(run.header.begin(), run.header.end(), col);
  if (it == run.header.end()) {
    std::string cols;
    for (const auto& h : run.header) cols += (cols.empty() ? "" : ", ") + h;
    throw std::invalid_argument("metric '" + expr + "': no column '" + col + "' (columns: " + cols + ")");
  }
  const auto& v = run.columns[static_cast<std::size_t>(it - run.header.begin())];
  if (v.empty()) return std::nan("");
  if (fn == "max_abs") { double m = 0; for (double x : v) m = std::max(m, std::fabs(x)); return m; }
  if (fn == "max") return *std::max_element(v.begin(), v.end());
  if (fn == "min") return *std::min_element(v.begin(), v.end());
  if (fn == "final") return v.back();
  if (fn == "mean") { double s = 0; for (double x : v) s += x; return s / static_cast<double>(v.size()); }
  if (fn == "rms") { double s = 0; for (double x : v) s += x * x; return std::sqrt(s / static_cast<double>(v.size())); }
  if (fn == "count_rising") { double c = 0; for (std::size_t k = 1; k < v.size(); ++k) if (v[k - 1] <= 0 && v[k] > 0) ++c; return c; }
  throw std::invalid_argument("metric '" + expr + "': unknown function '" + fn + "' (max_abs, max, min, final, mean, rms, count_rising)");
}

}  // namespace drillbond::app
