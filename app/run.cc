#include "app/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/h5_output.h"
#include "app/output.h"
#include "app/progress.h"
#include "app/static_state.h"
#include "compiler/codegen.h"

#ifndef DRILLBOND_VERSION
#define DRILLBOND_VERSION "unknown"
#endif

namespace drillbond::app {

namespace {

using OrderedJson = nlohmann::ordered_json;

std::string utc_timestamp(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

OrderedJson column_list(const std::vector<ColumnInfo>& columns) {
  OrderedJson list = OrderedJson::array();
  for (const auto& c : columns) list.push_back({{"name", c.name}, {"unit", c.unit}});
  return list;
}

// Everything run.json records, built with nlohmann::json so that any name (quotes, control
// characters, invalid UTF-8 replaced by U+FFFD) gives valid JSON. NaN and infinities become null.
struct RunRecord {
  std::string started_utc, format, input_sha256;
  std::vector<ColumnInfo> results_columns, energy_columns;
  std::vector<std::string> files;
};

std::string run_json(const RunReport& rep, const xml::ModelSpec& spec, const RunOptions& opt, const RunRecord& rec) {
  OrderedJson j;
  j["tool"] = "drillbond";
  j["tool_version"] = DRILLBOND_VERSION;
  j["model"] = spec.name;
  j["case"] = opt.case_name;
  j["input_file"] = spec.file;
  j["input_sha256"] = rec.input_sha256;
  j["started_utc"] = rec.started_utc;
  j["status"] = rep.ok ? "complete" : "partial";
  j["stop_reason"] = rep.stop_reason;
  j["message"] = rep.message;
  j["t_stop"] = rep.t_stop;
  j["t_end"] = rep.simulation.t_end;
  j["dt_out"] = rep.simulation.dt_out;
  j["integrator"] = rep.simulation.integrator;
  j["accuracy"] = rep.simulation.accuracy;
  j["max_step"] = rep.simulation.max_step;
  j["events_localized"] = rep.simulation.localize_events;
  j["rhs"] = rep.generated_rhs ? "generated" : "interpreter";
  j["steps"] = rep.stats.steps;
  j["rhs_evaluations"] = rep.stats.rhs_evaluations;
  j["failed_steps"] = rep.stats.failed_steps;
  j["events"] = rep.stats.events;
  OrderedJson sliding = OrderedJson::array();
  for (const auto& s : rep.stats.sliding)
    sliding.push_back(OrderedJson{{"surface", s.surface}, {"t_begin", s.t_begin}, {"t_end", s.t_end}});
  j["sliding"] = sliding;
  j["wall_seconds"] = rep.stats.wall_seconds;
  j["energy_max_relative_residual"] = rep.max_relative_residual;
  j["format"] = rec.format;
  j["files"] = rec.files;
  OrderedJson params = OrderedJson::object(), units = OrderedJson::object();
  for (const auto& [k, v] : rep.parameters) {
    params[k] = v;
    units[k] = spec.parameter_unit(k);
  }
  j["parameters"] = params;
  j["parameter_units"] = units;
  j["notes"] = rep.notes;
  j["columns"] = column_list(rec.results_columns);
  j["energy_columns"] = column_list(rec.energy_columns);
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// The results files of one run: CSV (results.csv + energy.csv) or HDF5 (results.h5).
class ResultsSink {
 public:
  ResultsSink(const std::string& dir, const std::string& format, const std::vector<ColumnInfo>& results,
              const std::vector<ColumnInfo>& energy, bool units_in_header) {
    if (format == "h5") {
      h5_ = std::make_unique<H5ResultsFile>(dir + "/results.h5", results, energy);
      return;
    }
    const auto header = [&](const std::vector<ColumnInfo>& cols) {
      std::vector<std::string> h;
      for (const auto& c : cols)
        h.push_back(units_in_header && !c.unit.empty() ? c.name + " [" + c.unit + "]" : c.name);
      return h;
    };
    results_ = std::make_unique<StreamingCsv>(dir + "/results.csv", header(results));
    energy_ = std::make_unique<StreamingCsv>(dir + "/energy.csv", header(energy));
  }
  bool results_row(const double* v, std::size_t n) { return h5_ ? h5_->results_row(v) : results_->row(v, n); }
  bool energy_row(const double* v, std::size_t n) { return h5_ ? h5_->energy_row(v) : energy_->row(v, n); }
  bool failed() const { return h5_ ? h5_->failed() : results_->failed() || energy_->failed(); }
  std::string error() const {
    if (h5_) return h5_->error();
    return results_->failed() ? results_->error() : energy_->error();
  }
  std::vector<std::string> file_names() const {
    if (h5_) return {"results.h5"};
    return {"results.csv", "energy.csv"};
  }
  std::string partial_name() const { return h5_ ? h5_->partial_path() : results_->partial_path(); }
  // Writes, syncs and closes every file and stages the renames. Throws OutputError.
  void finish(OutputSet& set, const std::vector<std::pair<std::string, std::string>>& h5_attributes) {
    if (h5_) {
      h5_->finish("complete", h5_attributes);
      set.add_staged(h5_->partial_path(), h5_->final_path());
      return;
    }
    results_->finish();
    energy_->finish();
    set.add_staged(results_->partial_path(), results_->final_path());
    set.add_staged(energy_->partial_path(), energy_->final_path());
  }
  void abandon(const std::string& reason, const std::vector<std::pair<std::string, std::string>>& h5_attributes) {
    if (h5_) {
      h5_->abandon(reason, h5_attributes);
      return;
    }
    results_->abandon(reason);
    energy_->abandon(reason);
  }

 private:
  std::unique_ptr<StreamingCsv> results_, energy_;
  std::unique_ptr<H5ResultsFile> h5_;
};

}  // namespace

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& i : integrator_catalog()) out.push_back(i.name);
    return out;
  }();
  return names;
}

double sample_memory_limit() {
  if (const char* v = std::getenv("DRILLBOND_SAMPLE_MEMORY_LIMIT")) {
    char* end = nullptr;
    const double bytes = std::strtod(v, &end);
    if (end != v && *end == '\0' && bytes > 0) return bytes;
  }
  return kDefaultSampleMemoryLimit;
}

RunReport run_model(const xml::ModelSpec& spec, const RunOptions& opt) {
  if (!opt.energy_audit && !opt.out_dir.empty())
    throw std::invalid_argument("run_model: energy_audit off is for runs in memory (energy.csv needs the audit)");
  RunReport rep;
  if (!opt.energy_audit) rep.max_relative_residual = rep.final_residual = std::nan("");
  RunRecord rec;
  rec.started_utc = utc_timestamp(std::chrono::system_clock::now());
  rep.case_name = opt.case_name;
  xml::BuildOptions bo;
  bo.overrides = opt.overrides;
  bo.simulation = opt.simulation;
  bo.compile.cache = opt.compile_cache;
  bo.integrators = integrator_names();
  auto built = xml::build(spec, bo);
  auto& model = *built.model;
  rep.notes = built.notes;
  rep.parameters = built.parameters;
  const auto& sim = built.simulation;
  rep.simulation = sim;
  rec.format = sim.format;
  if (sim.codegen) {
    const auto cg = enable_codegen(model);
    if (!cg.note.empty()) rep.notes.push_back(cg.note);
    rep.generated_rhs = cg.active;
  }

  IntegratorSettings is;
  is.method = sim.integrator;
  is.accuracy = sim.accuracy;
  is.max_step = sim.max_step;
  is.localize_events = sim.localize_events;
  is.t_end = sim.t_end;
  is.dt_out = sim.dt_out;
  // What sim still refuses after the settings' own check (a max_step below sim's floor) is refused
  // before any output file is created, and blamed on the option or the attribute that set it.
  const auto settings_error = [&spec, &sim](const std::invalid_argument& e) {
    using S = xml::SimulationSetting;
    const S which = std::string(e.what()).find("max_step") != std::string::npos ? S::MaxStep : S::Integrator;
    if (sim.from_command_line.count(which))
      throw xml::CommandLineSettingError(std::string(xml::option_name(which)) + ": " + e.what());
    const auto it = sim.in_file.find(which);
    throw ModelError(it != sim.in_file.end()          ? it->second
                     : sim.simulation_element.known() ? sim.simulation_element
                                                      : SourceLocation{spec.file, 0},
                     e.what());
  };
  try {
    validate_settings(is);
  } catch (const std::invalid_argument& e) {
    settings_error(e);
  }

  // <simulation start="static">: the run starts from the static equilibrium (solved before any file is
  // created). The audit's stored(0) is the initial state's, so its residual is shifted by the difference.
  std::vector<double> start_state(model.state_size());
  model.initial_state(start_state.data());
  double audit_offset = 0.0;
  if (sim.start == "static") {
    const StaticSolution s = solve_model_static(built, sim.start_where);
    const std::vector<double> initial = start_state;
    start_state.assign(s.x.data(), s.x.data() + s.x.size());
    audit_offset = model.stored_energy(0.0, start_state.data()) - model.stored_energy(0.0, initial.data());
    rep.notes.push_back("started from the static equilibrium (" + std::to_string(s.iterations) +
                        " Newton iterations, largest relative residual " + format_double(s.max_relative_residual) +
                        ")");
  }
  StartStateSystem system(model, start_state);

  rep.header.push_back("time");
  rep.units.push_back("s");
  for (std::size_t k = 0; k < built.probe_names.size(); ++k) {
    rep.header.push_back(built.probe_names[k]);
    rep.units.push_back(built.probe_units[k]);
  }
  rep.columns.assign(rep.header.size(), {});
  if (opt.keep_samples) {
    // The rows kept in memory (plots, metrics) are bounded and reserved now, so a run that cannot
    // fit fails at t = 0 with its size named, not hours later as a bare bad_alloc (and no vector
    // doubles past its final size). Untouched reserved pages cost no physical memory.
    const double rows = static_cast<double>(output_interval_count(is)) + 1;
    const double bytes = rows * static_cast<double>(rep.header.size()) * sizeof(double);
    const std::string size = format_double(rows) + " output rows x " + std::to_string(rep.header.size()) +
                             " columns in memory (" + format_double(bytes / 1e9) + " GB)";
    if (bytes > sample_memory_limit())
      throw OutOfMemory("out of memory: the run would keep " + size + " for its plots and metrics, more than the " +
                        format_double(sample_memory_limit() / 1e9) +
                        " GB limit (DRILLBOND_SAMPLE_MEMORY_LIMIT); run with --no-plots and no <metric>s to stream "
                        "the results to disk only, or increase dt_out");
    try {
      for (auto& c : rep.columns) c.reserve(static_cast<std::size_t>(rows));
    } catch (const std::bad_alloc&) {
      throw OutOfMemory("out of memory: the run keeps " + size +
                        " and that cannot be allocated; increase dt_out or shorten t_end");
    } catch (const std::length_error&) {
      throw OutOfMemory("out of memory: " + format_double(rows) + " output rows cannot be held in memory");
    }
  }
  const std::size_t np = model.probe_count();

  // Written columns: time, then every probe or the --probes selection in the order given.
  std::vector<std::size_t> written{0};
  if (opt.probes.empty()) {
    for (std::size_t k = 1; k < rep.header.size(); ++k) written.push_back(k);
  } else {
    for (const auto& name : opt.probes) {
      const auto it = std::find(rep.header.begin() + 1, rep.header.end(), name);
      if (it == rep.header.end()) {
        std::string names;
        for (std::size_t k = 1; k < rep.header.size(); ++k) names += (k > 1 ? ", " : "") + rep.header[k];
        throw ModelError({spec.file, 0}, "--probes: the model has no probe '" + name +
                                             "' (probes: " + (names.empty() ? "none" : names) + ")");
      }
      const auto index = static_cast<std::size_t>(it - rep.header.begin());
      if (std::find(written.begin(), written.end(), index) != written.end())
        throw ModelError({spec.file, 0}, "--probes: probe '" + name + "' given twice");
      written.push_back(index);
    }
  }
  for (std::size_t k : written) rec.results_columns.push_back({rep.header[k], rep.units[k]});
  rec.energy_columns = {{"time", "s"},       {"stored", "J"},   {"supplied", "J"},
                        {"dissipated", "J"}, {"residual", "J"}, {"relative_residual", "1"}};
  if (opt.on_built) opt.on_built(rep);

  std::vector<double> row(np + 1), written_row(written.size()), erow(6);
  std::unique_ptr<ResultsSink> sink;
  if (!opt.out_dir.empty()) {
    if (std::filesystem::is_regular_file(spec.file)) rec.input_sha256 = sha256_file(spec.file);
    create_output_folder(opt.out_dir);
    sink = std::make_unique<ResultsSink>(opt.out_dir, sim.format, rec.results_columns, rec.energy_columns,
                                         opt.units_in_header);
  }
  Progress progress(opt.label, sim.t_end, opt.quiet);
  double scale = 0.0;
  scale = std::fabs(model.stored_energy(0.0, start_state.data()));
  const auto observer = [&](double t, const double* x) {
    row[0] = t;
    model.sample_outputs(t, x, row.data() + 1);
    if (opt.keep_samples)
      for (std::size_t k = 0; k <= np; ++k) rep.columns[k].push_back(row[k]);
    if (!opt.energy_audit) {  // no sink either (checked above)
      progress.update(t);
      return true;
    }
    auto a = model.energy_audit(t, x);
    a.residual -= audit_offset;
    scale = std::max({scale, std::fabs(a.stored), std::fabs(a.supplied), std::fabs(a.dissipated)});
    const double rel = scale > 0 ? std::fabs(a.residual) / scale : 0.0;
    rep.max_relative_residual = std::max(rep.max_relative_residual, rel);
    rep.final_residual = a.residual;
    progress.update(t);
    if (!sink) return true;
    for (std::size_t k = 0; k < written.size(); ++k) written_row[k] = row[written[k]];
    erow = {t, a.stored, a.supplied, a.dissipated, a.residual, rel};
    // A failed write stops the run: continuing would only compute results that cannot be kept.
    return sink->results_row(written_row.data(), written_row.size()) && sink->energy_row(erow.data(), erow.size());
  };
  RunOutcome out;
  try {
    out = integrate(system, is, observer, opt.interrupt);
  } catch (const std::invalid_argument& e) {
    settings_error(e);
  }
  progress.finish();
  rep.stats = out.stats;
  rep.ok = out.reason == StopReason::Completed;
  rep.message = out.message;
  rep.stop_reason = to_string(out.reason);
  rep.t_stop = out.t_stop;
  if (rep.max_relative_residual > kEnergyAuditWarning) {
    char reached[32];
    std::snprintf(reached, sizeof reached, "%.3g", rep.max_relative_residual);
    rep.energy_warning = std::string("energy audit: the residual reached ") + reached +
                         " of the energy scale (warning above " + format_double(kEnergyAuditWarning) +
                         "): energy is not conserved; tighten --accuracy or check laws that depend on t";
    rep.notes.push_back(rep.energy_warning);
  }
  if (!sink) return rep;
  if (sink->failed()) {
    rep.ok = false;
    rep.output_failed = true;
    rep.stop_reason = "write failed";
    rep.message = sink->error();
  }
  const auto h5_attributes = [&] {
    return std::vector<std::pair<std::string, std::string>>{{"run_json", run_json(rep, spec, opt, rec)},
                                                            {"model", spec.name},
                                                            {"case", opt.case_name},
                                                            {"tool_version", DRILLBOND_VERSION},
                                                            {"input_sha256", rec.input_sha256}};
  };
  if (rep.ok) {
    OutputSet set;
    try {
      rec.files = sink->file_names();
      sink->finish(set, h5_attributes());
      if (opt.before_commit) opt.before_commit(rep, set);
      set.stage_text(opt.out_dir + "/run.json", run_json(rep, spec, opt, rec));
      set.commit();
      for (const auto& f : rec.files) rep.files.push_back(opt.out_dir + "/" + f);
      return rep;
    } catch (const std::exception& e) {
      // Nothing has been renamed unless commit() itself failed part-way (reported the same way).
      set.discard();
      rep.ok = false;
      rep.output_failed = true;
      rep.stop_reason = "write failed";
      rep.message = e.what();
      sink->abandon(rep.message, {});
    }
  } else {
    sink->abandon(rep.message, h5_attributes());
  }
  rec.files = {};
  try {
    write_file_atomic(opt.out_dir + "/run.partial.json", run_json(rep, spec, opt, rec));
  } catch (const OutputError& e) {
    if (!rep.output_failed) {
      rep.output_failed = true;
      rep.message += "; " + std::string(e.what());
    }
  }
  return rep;
}

double evaluate_metric(const RunReport& run, const std::string& expr, const TimeWindow& window) {
  const auto call = xml::parse_metric_call(expr);
  if (!call) throw std::invalid_argument("metric '" + expr + "' is not of the form function(column)");
  const auto& [fn, col] = *call;
  const auto it = std::find(run.header.begin(), run.header.end(), col);
  if (it == run.header.end()) {
    std::string cols;
    for (const auto& h : run.header) cols += (cols.empty() ? "" : ", ") + h;
    throw std::invalid_argument("metric '" + expr + "': no column '" + col + "' (columns: " + cols + ")");
  }
  if (run.columns.empty()) return std::nan("");
  try {
    return window_metric(fn, run.columns.front(), run.columns[static_cast<std::size_t>(it - run.header.begin())],
                         window);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("metric '" + expr + "': " + e.what());
  }
}

}  // namespace drillbond::app
