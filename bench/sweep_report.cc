// Compile once, run many (docs/performance.md, "Sweeps: compile once, run many"): for the cases of
// a single-span contact sweep, the CPU time to build and compile one case without and with the
// sweep's shared CompileCache, against the simulation of that case; then a sweep of many cases on
// one and on two threads (wall clock and process CPU). A report, not a timed test: it prints a table and checks
// nothing about speed.
//   drillbond_bench_sweep [--smoke] [--cases N] [--t-run SECONDS] [MODEL]
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "app/run.h"
#include "app/sweep.h"
#include "compiler/codegen.h"
#include "xml/model_file.h"

namespace db = drillbond;

namespace {

double clock_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
// The process's CPU time (the sweeps' threads) and this thread's (the per-case probes: other
// processes on a loaded machine do not count, the sweep's finished threads neither).
double cpu_seconds() { return clock_seconds(CLOCK_PROCESS_CPUTIME_ID); }
double thread_cpu_seconds() { return clock_seconds(CLOCK_THREAD_CPUTIME_ID); }

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double wob_of(int k, int n) { return 100e3 + 100e3 * k / std::max(1, n - 1); }

}  // namespace

int main(int argc, char** argv) {
  std::string model = DRILLBOND_SOURCE_DIR "/models/single_span_contact.xml";
  int cases = 1000, probe_cases = 50;
  double t_run = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--smoke") {
      cases = 20;
      probe_cases = 5;
      t_run = 0.2;
    } else if (a == "--cases" && i + 1 < argc) {
      cases = std::atoi(argv[++i]);
    } else if (a == "--t-run" && i + 1 < argc) {
      t_run = std::atof(argv[++i]);
    } else {
      model = a;
    }
  }
  const auto spec = db::xml::parse_file(model);
  const std::string t_run_text = std::to_string(t_run);

  // The sweep's own plan (as the sweep below builds it), for its point computation without the files.
  db::app::SweepOptions plan_options;
  plan_options.model = model;
  plan_options.analysis = "simulate";
  db::app::SweepRange plan_range;
  plan_range.name = "WOB";
  plan_range.start = 100e3;
  plan_range.stop = 200e3;
  // Every probe case below gets a WOB value of its own: a sweep's points are all different values, and
  // a repeated value would find its parameter expressions in the thread's memo (graph/law.h).
  constexpr int kRounds = 3, kProbes = 4;
  const int slots = kRounds * kProbes * probe_cases;
  auto slot = [probe_cases](int round, int probe, int k) { return (round * kProbes + probe) * probe_cases + k; };
  plan_range.count = slots;
  plan_options.ranges = {plan_range};
  plan_options.sets = {"t_run=" + t_run_text};
  plan_options.quiet = true;
  const db::app::SweepPlan plan(plan_options);

  // 1. Build + compile one case (parse done once, as a sweep does), without and with the cache,
  // 2. one whole case as `simulate` runs it (build, compile, integrate with the energy audit, samples
  // in memory), 3. one sweep point (SweepPlan::compute: the same run without the audit, its metrics
  // and CSV cells). Best of three rounds of each: on a loaded machine the minimum is the least
  // disturbed measurement; the rounds interleave the probes so that load drift hits them alike.
  double build_cold = 1e300, build_cached = 1e300, case_cpu = 1e300, integration = 0, point_cpu = 1e300;
  double case_repeated_cpu = 1e300;
  for (int round = 0; round < kRounds; ++round) {
    const double c0 = thread_cpu_seconds();
    for (int k = 0; k < probe_cases; ++k) {
      db::xml::BuildOptions bo;
      bo.overrides = {{"WOB", wob_of(slot(round, 0, k), slots)}, {"t_run", t_run}};
      (void)db::xml::build(spec, bo);
    }
    build_cold = std::min(build_cold, (thread_cpu_seconds() - c0) / probe_cases);
    const auto cache = std::make_shared<db::CompileCache>();
    const double c1 = thread_cpu_seconds();
    for (int k = 0; k < probe_cases; ++k) {
      db::xml::BuildOptions bo;
      bo.overrides = {{"WOB", wob_of(slot(round, 1, k), slots)}, {"t_run", t_run}};
      bo.compile.cache = cache;
      (void)db::xml::build(spec, bo);
    }
    build_cached = std::min(build_cached, (thread_cpu_seconds() - c1) / probe_cases);
    if (round == 0)
      std::printf("cache: %zu structures, %zu hits, %zu misses over %d builds\n", cache->structures(), cache->hits(),
                  cache->misses(), probe_cases);

    const auto run_cache = std::make_shared<db::CompileCache>();
    double wall = 0;
    const double c2 = thread_cpu_seconds();
    for (int k = 0; k < probe_cases; ++k) {
      db::app::RunOptions ro;
      ro.overrides = {{"WOB", wob_of(slot(round, 2, k), slots)}, {"t_run", t_run}};
      ro.quiet = true;
      ro.compile_cache = run_cache;
      const auto rep = db::app::run_model(spec, ro);
      wall += rep.stats.wall_seconds;
    }
    const double per_case = (thread_cpu_seconds() - c2) / probe_cases;
    if (per_case < case_cpu) {
      case_cpu = per_case;
      integration = wall / probe_cases;
    }

    const double c3 = thread_cpu_seconds();
    for (int k = 0; k < probe_cases; ++k) (void)plan.compute(static_cast<std::size_t>(slot(round, 3, k)), nullptr);
    point_cpu = std::min(point_cpu, (thread_cpu_seconds() - c3) / probe_cases);

    // The whole case again on values this thread has seen (round 0's cold builds): what the memo saves.
    const double c4 = thread_cpu_seconds();
    for (int k = 0; k < probe_cases; ++k) {
      db::app::RunOptions ro;
      ro.overrides = {{"WOB", wob_of(slot(0, 0, k), slots)}, {"t_run", t_run}};
      ro.quiet = true;
      ro.compile_cache = run_cache;
      (void)db::app::run_model(spec, ro);
    }
    case_repeated_cpu = std::min(case_repeated_cpu, (thread_cpu_seconds() - c4) / probe_cases);
  }

  // 4. The sweep command's own path (plan, points, rows appended to sweep.partial.csv and flushed,
  // sweep.csv written), on 1 and 2 threads, alternating, best (least wall) of three of each, with
  // generated code (the default: one object for every point); then one 1-thread sweep on the interpreter.
  const auto out = std::filesystem::temp_directory_path() / ("drillbond_bench_sweep_" + std::to_string(::getpid()));
  double sweep_wall[2] = {1e300, 1e300}, sweep_cpu[2] = {0, 0}, interpreted_wall = 0;
  std::size_t compiles_first = 0, compiles_rest = 0;  // compiler runs during the first sweep / the others
  for (int round = 0; round < 7; ++round) {
    const bool interpreted = round == 6;
    const unsigned threads = interpreted ? 1 : 1 + static_cast<unsigned>(round % 2);
    db::app::SweepOptions o;
    o.model = model;
    o.out_dir = (out / std::to_string(threads)).string();
    o.analysis = "simulate";
    db::app::SweepRange r;
    r.name = "WOB";
    r.start = 100e3;
    r.stop = 200e3;
    r.count = cases;
    o.ranges = {r};
    o.sets = {"t_run=" + t_run_text};
    o.threads = threads;
    o.quiet = true;
    o.plots = false;
    o.codegen = !interpreted;
    const std::size_t compiles_before = db::codegen_compiles();
    const double w0 = wall_seconds(), c0 = cpu_seconds();
    db::app::run_sweep(o);
    const double wall = wall_seconds() - w0, cpu = cpu_seconds() - c0;
    (round == 0 ? compiles_first : compiles_rest) += db::codegen_compiles() - compiles_before;
    if (interpreted) {
      interpreted_wall = wall;
      continue;
    }
    if (wall < sweep_wall[threads - 1]) {
      sweep_wall[threads - 1] = wall;
      sweep_cpu[threads - 1] = cpu;
    }
  }
  std::filesystem::remove_all(out);

  std::printf("model %s, t_run = %g s, %u hardware threads\n", model.c_str(), t_run,
              std::thread::hardware_concurrency());
  std::printf("%-52s %12s\n", "per case", "ms");
  std::printf("%-52s %12.3f\n", "build + compile, no cache (CPU)", 1e3 * build_cold);
  std::printf("%-52s %12.3f\n", "build + compile, shared CompileCache (CPU)", 1e3 * build_cached);
  std::printf("%-52s %12.3f\n", "whole case: build, compile, simulate + audit (CPU)", 1e3 * case_cpu);
  std::printf("%-52s %12.3f\n", "the same on values seen before (expression memo)", 1e3 * case_repeated_cpu);
  std::printf("%-52s %12.3f\n", "of which integration (wall, RunStats)", 1e3 * integration);
  // The simulation is what a case costs beyond its build: the ratio is the sweep's overhead per case.
  const double simulation = case_cpu - build_cached;
  std::printf("%-52s %12.3f\n", "simulation = whole case - build (CPU)", 1e3 * simulation);
  std::printf("case / simulation: %.2fx (CPU of this thread, best of 3 rounds of %d cases)\n", case_cpu / simulation,
              probe_cases);
  std::printf("%-52s %12.3f\n", "sweep point: whole case, no audit, metrics, cells (CPU)", 1e3 * point_cpu);
  std::printf("%-52s %12.3f\n", "1-thread sweep, process CPU per case", 1e3 * sweep_cpu[0] / cases);
  std::printf("%-52s %12.3f\n", "  of which beyond its points (rows, files, plan)",
              1e3 * (sweep_cpu[0] / cases - point_cpu));
  std::printf(
      "sweep of %d cases (best of 3): 1 thread %.3f s wall (%.3f s CPU), 2 threads %.3f s wall (%.3f s CPU): %.2fx\n",
      cases, sweep_wall[0], sweep_cpu[0], sweep_wall[1], sweep_cpu[1], sweep_wall[0] / sweep_wall[1]);
  std::printf("per case in the 1-thread sweep: %.3f ms wall\n", 1e3 * sweep_wall[0] / cases);
  // The per-case probes above run the first case of the structure (generated code is the default), so the
  // one compile happens there; 0 when an earlier process left the object in the cache folder.
  std::printf(
      "generated code: %zu compiler run(s) in all (every case one structure), %zu in the 6 sweeps of %d cases\n",
      db::codegen_compiles(), compiles_first + compiles_rest, cases);
  std::printf("per case in a 1-thread sweep on the interpreter (--codegen off, one run): %.3f ms wall\n",
              1e3 * interpreted_wall / cases);
  return 0;
}
