#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "app/commands.h"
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
}

std::map<std::string, double> parse_sets(const std::vector<std::string>& sets) {
  std::map<std::string, double> out;
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw CLI::ValidationError("--set", "expected NAME=VALUE, got '" + s + "'");
    try {
      out[s.substr(0, eq)] = evaluate_constant_expression(s.substr(eq + 1), out);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--set", s + ": " + e.what());
    }
  }
  return out;
}

namespace {

struct SimulateArgs {
  std::string model, out_dir, integrator, case_name;
  std::vector<std::string> sets;
  double t_end = 0, dt_out = 0, accuracy = 0, max_step = -1;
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
  if (!dir.empty()) std::cout << "  results: " << dir << "/results.csv" << (r.ok ? "" : ".partial") << "\n";
}

int simulate(const SimulateArgs& a) {
  const auto spec = xml::parse_file(a.model);
  RunOptions base;
  base.overrides = parse_sets(a.sets);
  if (a.t_end > 0) base.t_end = a.t_end;
  if (a.dt_out > 0) base.dt_out = a.dt_out;
  if (a.accuracy > 0) base.accuracy = a.accuracy;
  if (a.max_step >= 0) base.max_step = a.max_step;
  if (!a.integrator.empty()) base.integrator = a.integrator;
  if (a.no_events) base.events = false;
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
  cmd->add_option("--t-end", args->t_end, "End time [s] (overrides <simulation t_end>)")->check(CLI::PositiveNumber);
  cmd->add_option("--dt-out", args->dt_out, "Output interval [s]")->check(CLI::PositiveNumber);
  cmd->add_option("--integrator", args->integrator, "Integrator name (see `drillbond integrators`)");
  cmd->add_option("--accuracy", args->accuracy, "Relative/absolute accuracy")->check(CLI::Range(1e-14, 0.5));
  cmd->add_option("--max-step", args->max_step, "Maximum step [s] (0 = none)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", args->sets, "Parameter override NAME=VALUE (repeatable)");
  cmd->add_option("--case", args->case_name, "Run only this case");
  cmd->add_flag("--no-plots", args->no_plots, "Do not write plots");
  cmd->add_flag("--no-events", args->no_events, "Do not localise contact events");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress output");
  cmd->callback([args, &exit_code] { exit_code = simulate(*args); });
}

}  // namespace drillbond::app
