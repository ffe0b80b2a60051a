#include <csignal>
#include <filesystem>
#include <iostream>

#include "app/commands.h"
#include "app/output.h"
#include "app/plots.h"
#include "app/run.h"

namespace drillbond::app {

std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void on_signal(int) { interrupt_flag().store(true); }
}  // namespace

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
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
  std::string model, out_dir, case_name;
  std::vector<std::string> sets;
  double t_end = 0, dt_out = 0, accuracy = 0, max_step = 0;
  std::string integrator;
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
  for (const auto& n : r.notes) std::cout << "  note: " << n << "\n";
  if (!r.energy_warning.empty()) std::cerr << "warning: " << (r.case_name.empty() ? "" : "case " + r.case_name + ": ") << r.energy_warning << "\n";
  if (!dir.empty()) std::cout << "  results: " << dir << "/results.csv" << (r.ok ? "" : ".partial") << "\n";
}

int simulate(const SimulateArgs& a) {
  const auto spec = xml::parse_file(a.model);
  RunOptions base;
  base.overrides = parse_sets(a.sets, spec);
  base.simulation = a.settings;
  if (a.no_events) base.simulation.localize_events = false;
  base.quiet = a.quiet;
  base.interrupt = &interrupt_flag();
  const std::string root = a.out_dir.empty() ? "results/" + spec.name : a.out_dir;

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
  if (cases.empty()) xml::simulation_settings(spec, base.overrides, base.simulation);
  for (const auto* c : cases) xml::simulation_settings(spec, xml::case_overrides(spec, *c, base.overrides), base.simulation);
  std::vector<RunReport> reports;
  std::vector<std::string> warnings;
  int code = kOk;
  auto one = [&](const xml::CaseSpec* c) {
    RunOptions o = base;
    if (c) o.overrides = xml::case_overrides(spec, *c, base.overrides);
    o.out_dir = c ? root + "/" + c->name : root;
    o.label = c ? c->name : spec.name;
    auto r = run_model(spec, o);
    r.case_name = c ? c->name : "";
    print_report(r, o.out_dir);
    if (!a.no_plots && r.ok) {
      for (const auto& f : write_run_plots(spec, r, o.out_dir, warnings)) std::cout << "  plot: " << f << "\n";
    }
    if (!r.ok) code = interrupt_flag().load() ? kInterrupted : kRunFailed;
    reports.push_back(std::move(r));
  };
  if (cases.empty()) one(nullptr);
  for (const auto* c : cases) {
    if (code != kOk) break;
    one(c);
  }
  if (!a.no_plots && code == kOk && !cases.empty()) {
    std::filesystem::create_directories(root);
    for (const auto& f : write_overlay_plots(spec, reports, root, warnings)) std::cout << "plot: " << f << "\n";
  }
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  return code;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Integrate a model (every case, or --case NAME) and write CSV results and plots");
  cmd->add_option("model", args->model, "Model file (XML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->out_dir, "Output folder (default results/<model name>; cases go to <folder>/<case>)");
  // No range checks here: the values go through the same rules as <simulation> (xml/simulation_settings.h).
  cmd->add_option("--t-end", args->t_end, "End time [s] (overrides <simulation t_end>; > 0)");
  cmd->add_option("--dt-out", args->dt_out, "Output interval [s] (> 0; at most 1e8 rows)");
  std::vector<std::string> integrators;
  for (const auto& i : integrator_catalog()) integrators.push_back(i.name);
  cmd->add_option("--integrator", args->integrator, "Integrator name (see `drillbond integrators`)")
      ->check(CLI::IsMember(integrators));
  cmd->add_option("--accuracy", args->accuracy, "Relative/absolute accuracy, in [1e-14, 0.5]");
  cmd->add_option("--max-step", args->max_step, "Maximum step [s] (0 = none; else >= t_end * 1e-9)");
  cmd->add_option("--set", args->sets, "Parameter override NAME=VALUE (repeatable)");
  cmd->add_option("--case", args->case_name, "Run only this case");
  cmd->add_flag("--no-plots", args->no_plots, "Do not write plots");
  cmd->add_flag("--no-events", args->no_events, "Do not localise contact events");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress output");
  cmd->callback([args, cmd, &exit_code] {
    auto given = [cmd](const char* option) { return cmd->count(option) > 0; };
    if (given("--t-end")) args->settings.t_end = args->t_end;
    if (given("--dt-out")) args->settings.dt_out = args->dt_out;
    if (given("--accuracy")) args->settings.accuracy = args->accuracy;
    if (given("--max-step")) args->settings.max_step = args->max_step;
    if (given("--integrator")) args->settings.integrator = args->integrator;
    exit_code = simulate(*args);
  });
}

}  // namespace drillbond::app
