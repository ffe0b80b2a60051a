#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "app/commands.h"
#include "app/model_metrics.h"
#include "app/output.h"
#include "app/plots.h"
#include "app/run.h"

namespace drillbond::app {

std::atomic<bool>& interrupt_flag() { return cancel_flag(); }

namespace {

// The first SIGINT/SIGTERM sets the cancellation flag that every long loop polls and arms a
// watchdog: a phase that cannot poll (one LAPACK call on a large matrix, a read blocked on a FIFO)
// is ended by SIGALRM after kCancelGraceSeconds. A second signal ends the program at once.
constexpr unsigned kCancelGraceSeconds = 3;

void exit_interrupted(const char* why) {
  (void)!::write(2, why, __builtin_strlen(why));  // async-signal-safe
  ::_exit(kInterrupted);
}

extern "C" void on_signal(int) {
  if (cancel_flag().exchange(true)) exit_interrupted("drillbond: interrupted (second signal)\n");
  ::alarm(kCancelGraceSeconds);
}

extern "C" void on_watchdog(int) {
  exit_interrupted("drillbond: interrupted (a phase that cannot be cancelled did not stop within 3 s)\n");
}

}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking read returns EINTR and its loop sees the flag
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sa.sa_handler = on_watchdog;
  sigaction(SIGALRM, &sa, nullptr);
  // A file-size limit (ulimit -f) then fails the write with EFBIG, reported like a full disk,
  // instead of killing the process with a core dump.
  sa.sa_handler = SIG_IGN;
  sigaction(SIGXFSZ, &sa, nullptr);
}

std::map<std::string, double> parse_sets(const std::vector<std::string>& sets, const xml::ModelSpec& spec) {
  std::map<std::string, double> out;
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw CLI::ValidationError("--set", "expected NAME=VALUE, got '" + s + "'");
    // VALUE sees the model's parameters as the earlier --set values leave them, and those values.
    auto scope = xml::parameter_values(spec, out);
    for (const auto& [name, value] : out) scope[name] = value;
    try {
      out[s.substr(0, eq)] = evaluate_constant_expression(s.substr(eq + 1), scope);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--set", s + ": " + e.what());
    }
  }
  return out;
}

namespace {

struct SimulateArgs {
  std::string model, out_dir, case_name, format;
  std::vector<std::string> sets, probes;
  bool units_header = false;
  double t_end = 0, dt_out = 0, accuracy = 0, max_step = 0;
  std::string integrator, codegen;
  std::optional<double> from;
  xml::SimulationOverrides settings;  // only the options given; validated with the model's values
  bool no_plots = false, quiet = false, no_events = false;
};

void print_report(const RunReport& r, const std::string& dir) {
  std::cout << (r.case_name.empty() ? std::string("run") : "case " + r.case_name) << ": "
            << (r.ok ? "complete" : "STOPPED: " + r.message) << "\n"
            << "  integrator " << r.stats.method << ": " << r.stats.steps << " steps, " << r.stats.rhs_evaluations
            << " RHS evaluations, " << r.stats.failed_steps << " failed, " << r.stats.events << " events, "
            << r.stats.wall_seconds << " s\n"
            << "  energy audit: max |residual| / energy scale = " << r.max_relative_residual << "\n";
  for (const auto& s : r.stats.sliding)
    std::cout << "  sliding on " << s.surface << " from t = " << s.t_begin << " to " << s.t_end << " s\n";
  for (const auto& n : r.notes) std::cout << "  note: " << n << "\n";
  if (!r.energy_warning.empty())
    std::cerr << "warning: " << (r.case_name.empty() ? "" : "case " + r.case_name + ": ") << r.energy_warning << "\n";
  if (!dir.empty()) {
    const std::string file = r.simulation.format == "h5" ? "/results.h5" : "/results.csv";
    if (r.output_failed) std::cout << "  results NOT written (previous results kept): " << r.message << "\n";
    else std::cout << "  results: " << dir << file << (r.ok ? "" : ".partial") << "\n";
  }
}

int simulate(const SimulateArgs& a) {
  const auto spec = xml::parse_file(a.model);
  check_model_metrics(spec);
  RunOptions base;
  base.overrides = parse_sets(a.sets, spec);
  base.simulation = a.settings;
  if (a.no_events) base.simulation.localize_events = false;
  base.probes = a.probes;
  base.units_in_header = a.units_header;
  base.quiet = a.quiet;
  // Only plots and metrics read the samples back: without them the rows are streamed to disk only.
  base.keep_samples = !a.no_plots || !spec.metrics.empty();
  base.interrupt = &interrupt_flag();
  const std::string root = a.out_dir.empty() ? "results/" + spec.name : a.out_dir;
  // Every plot reference is resolved before a run starts (exit 1, nothing written), so a bad
  // <plot> can no longer fail after the results were replaced.
  base.on_built = [&spec, &a](const RunReport& built) {
    for (const auto& m : spec.metrics)
      resolve_window(m.from_expr, m.to_expr, a.from, built.parameters, m.where, "metric '" + m.name + "'");
    if (!a.no_plots) check_plots(spec, built);
  };

  std::vector<const xml::CaseSpec*> cases;
  for (const auto& c : spec.cases)
    if (a.case_name.empty() || c.name == a.case_name) cases.push_back(&c);
  if (!a.case_name.empty() && cases.empty()) {
    std::string names;
    for (const auto& c : spec.cases) names += (names.empty() ? "" : ", ") + c.name;
    throw ModelError({spec.file, 0}, "no case '" + a.case_name + "' (cases: " + (names.empty() ? "none" : names) + ")");
  }
  // Every run's settings are checked before the first one starts: a bad --t-end fails as a command
  // line error, not after some cases were written.
  if (cases.empty()) xml::simulation_settings(spec, base.overrides, base.simulation, integrator_names());
  for (const auto* c : cases)
    xml::simulation_settings(spec, xml::case_overrides(spec, *c, base.overrides), base.simulation, integrator_names());
  std::vector<RunReport> reports;
  std::vector<std::string> warnings, plot_files;
  std::string all_metrics = "case,metric,value,unit,from,to,expression\n";
  // One run at a time per output folder (a second one is refused, exit 4).
  create_output_folder(root);
  const OutputFolderLock lock(root);
  int code = kOk;
  auto one = [&](const xml::CaseSpec* c) {
    RunOptions o = base;
    if (c) o.overrides = xml::case_overrides(spec, *c, base.overrides);
    o.out_dir = c ? root + "/" + c->name : root;
    o.label = c ? c->name : spec.name;
    o.case_name = c ? c->name : "";
    plot_files.clear();
    std::string metrics_table;
    // Metrics and plots are made before the results are committed and renamed together with them.
    o.before_commit = [&](const RunReport& r, OutputSet& staged) {
      if (!spec.metrics.empty()) {
        const auto values = evaluate_model_metrics(spec, r, a.from);
        metrics_table = metrics_csv(values);
        staged.stage_text(o.out_dir + "/metrics.csv", metrics_table);
        for (const auto& v : values)
          std::cout << "  metric " << v.name << " = " << format_double(v.value) << (v.unit.empty() ? "" : " " + v.unit)
                    << "\n";
      }
      if (!a.no_plots) plot_files = write_run_plots(spec, r, o.out_dir, warnings, staged, a.from);
    };
    auto r = run_model(spec, o);
    print_report(r, o.out_dir);
    if (r.ok && !metrics_table.empty()) {
      std::cout << "  metrics: " << o.out_dir << "/metrics.csv\n";
      for (std::size_t pos = metrics_table.find('\n') + 1;
           pos < metrics_table.size();) {  // every row, after the header
        const auto nl = metrics_table.find('\n', pos);
        all_metrics += r.case_name + "," + metrics_table.substr(pos, nl - pos + 1);
        pos = nl + 1;
      }
    }
    if (r.ok)
      for (const auto& f : plot_files) std::cout << "  plot: " << f << "\n";
    if (!r.ok) code = r.output_failed ? kOutputError : interrupt_flag().load() ? kInterrupted : kRunFailed;
    reports.push_back(std::move(r));
  };
  if (cases.empty()) one(nullptr);
  for (const auto* c : cases) {
    if (code != kOk) break;
    one(c);
  }
  if (code == kOk && !cases.empty() && !spec.metrics.empty()) {
    write_file_atomic(root + "/metrics.csv", all_metrics);
    std::cout << "metrics of every case: " << root << "/metrics.csv\n";
  }
  if (!a.no_plots && code == kOk && !cases.empty()) {
    OutputSet staged;
    try {
      const auto files = write_overlay_plots(spec, reports, root, warnings, staged, a.from);
      staged.commit();
      for (const auto& f : files) std::cout << "plot: " << f << "\n";
    } catch (const std::exception& e) {
      staged.discard();
      std::cerr << "error: overlay plots: " << e.what() << " (previous plots kept)\n";
      code = kOutputError;
    }
  }
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  if (code == kOutputError) std::cerr << "error: results could not be written; the previous results were kept\n";
  return code;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd =
      app.add_subcommand("simulate", "Integrate a model (every case, or --case NAME) and write CSV results and plots");
  cmd->add_option("model", args->model, "Model file (XML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->out_dir,
                  "Output folder (default results/<model name>; cases go to <folder>/<case>)");
  // No range checks here: the values go through the same rules as <simulation> (xml/simulation_settings.h).
  cmd->add_option("--t-end", args->t_end, "End time [s] (overrides <simulation t_end>; > 0)");
  cmd->add_option("--dt-out", args->dt_out, "Output interval [s] (> 0; at most 1e8 rows)");
  std::vector<std::string> integrators;
  for (const auto& i : integrator_catalog()) integrators.push_back(i.name);
  cmd->add_option("--integrator", args->integrator, "Integrator name (see `drillbond integrators`)")
      ->check(CLI::IsMember(integrators));
  cmd->add_option("--accuracy", args->accuracy, "Relative/absolute accuracy, in [1e-14, 0.5]");
  cmd->add_option("--max-step", args->max_step, "Maximum step [s] (0 = none; else >= t_end * 1e-8)");
  cmd->add_option("--set", args->sets, "Parameter override NAME=VALUE (repeatable)");
  cmd->add_option("--case", args->case_name, "Run only this case");
  cmd->add_option("--format", args->format, "Results files: csv (results.csv + energy.csv, default) or h5 (results.h5)")
      ->check(CLI::IsMember({"csv", "h5"}));
  cmd->add_option("--probes", args->probes,
                  "Write only these probe columns (comma-separated, in this order; time is always first)")
      ->delimiter(',');
  cmd->add_flag("--units-header", args->units_header, "CSV header cells as 'name [unit]'");
  cmd->add_option("--from", args->from,
                  "Start [s] of the window for <metric>s and <plot>s without their own from= (steady state after a "
                  "transient); default: the whole run");
  cmd->add_flag("--no-plots", args->no_plots, "Do not write plots");
  cmd->add_flag("--no-events", args->no_events, "Do not localise contact events");
  cmd->add_option("--codegen", args->codegen,
                  "on (default; DRILLBOND_CODEGEN=off makes off the default): compile the RHS to native code, "
                  "once per model structure (cached; interpreter if no compiler); off: interpreter (overrides "
                  "<simulation codegen>)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_flag("-q,--quiet", args->quiet, "No progress output");
  cmd->callback([args, cmd, &exit_code] {
    auto given = [cmd](const char* option) { return cmd->count(option) > 0; };
    if (given("--t-end")) args->settings.t_end = args->t_end;
    if (given("--dt-out")) args->settings.dt_out = args->dt_out;
    if (given("--accuracy")) args->settings.accuracy = args->accuracy;
    if (given("--max-step")) args->settings.max_step = args->max_step;
    if (given("--integrator")) args->settings.integrator = args->integrator;
    if (given("--format")) args->settings.format = args->format;
    if (given("--codegen")) args->settings.codegen = args->codegen == "on";
    exit_code = simulate(*args);
  });
}

}  // namespace drillbond::app
