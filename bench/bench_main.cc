// drillbond_bench: Google Benchmark programs for the framework's performance targets
// (docs/performance.md). Groups, by name prefix:
//   Rhs/...       one f(t, x) evaluation: framework (CompiledModel::derivatives) vs hand-written
//   AllocStep/... heap allocations per accepted integrator step after set-up (differenced runs)
//   Run/...       whole runs of the contact model: 100 s simulated, output every 1 ms into a buffer
//   Ensemble/...  the same over 32 initial amplitudes (ensemble means); Divergence/... where two trajectories part
//   Catalog/...   every method of integrator_catalog() on the contact model, events on/off
//   Build/..., ChainRhs/...  model build time and RHS time vs size (chains of masses and springs)
//   .../codegen   the same with the generated RHS (compiler/codegen.h); Codegen/... its compile and load cost
// `--smoke` (first argument) shortens everything for CI: one iteration each, 1 s runs, 0.2 s catalog runs.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <thread>

#include <time.h>
#include <unistd.h>

#include <boost/numeric/odeint.hpp>

#include "bench/alloc_counter.h"
#include "bench/models.h"
#include "compiler/codegen.h"
#include "sim/integrator.h"

namespace db = drillbond;
namespace bn = drillbond::bench;

namespace {

bool g_smoke = false;
bool g_failed = false;  // a model mismatch or failed run: main returns 1 (for CI)

void fail(benchmark::State& state, const std::string& why) {
  g_failed = true;
  state.SkipWithError(why.c_str());
}
double run_t_end() { return g_smoke ? 1.0 : 100.0; }
double catalog_t_end() { return g_smoke ? 0.2 : 1.0; }
constexpr double kDtOut = 1e-3, kAccuracy = 1e-6;
constexpr double kCatalogTimeout = 10.0;  // seconds of wall time per catalog run

bn::SpanSpec contact_a() { return {}; }
bn::SpanSpec contact_b() {
  bn::SpanSpec s;
  s.modes = 50;
  s.points = {2.1, 5.3, 7.7};
  return s;
}

// Generated code: one cache folder per benchmark process (the compile benchmarks use fresh ones).
std::string bench_cache_dir() {
  static const std::string d = "/tmp/drillbond_bench_codegen_" + std::to_string(::getpid());
  return d;
}
bool use_codegen(benchmark::State& state, db::CompiledModel& m) {
  db::CodegenOptions o;
  o.cache_dir = bench_cache_dir();
  const auto r = db::enable_codegen(m, o);
  if (!r.active) fail(state, "codegen: " + r.note);
  return r.active;
}

void set_alloc_counter(benchmark::State& state, long allocs) {
  state.counters["allocs_per_eval"] =
      benchmark::Counter(static_cast<double>(allocs) / static_cast<double>(state.iterations()));
}

// ---- 1. RHS --------------------------------------------------------------------------------------

void rhs_framework(benchmark::State& state, bn::SpanModel& sm, bool codegen = false) {
  if (codegen && !use_codegen(state, *sm.model)) return;
  const auto xh = bn::span_test_state(sm.params);
  std::vector<double> x(sm.model->state_size(), 0.0), dx(sm.model->state_size());
  for (std::size_t i = 0; i < xh.size(); ++i) x[sm.perm[i]] = xh[i];
  bn::ModalContactRhs hand(sm.params);
  const double diff = bn::compare_rhs(*sm.model, hand, sm.perm, xh);
  if (diff > 1e-12) fail(state, "framework and hand-written f differ: rel " + std::to_string(diff));
  const long a0 = bn::allocation_count();
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    sm.model->derivatives(0.0, x.data(), dx.data());
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
  set_alloc_counter(state, bn::allocation_count() - a0);
  state.counters["states"] = static_cast<double>(sm.model->state_size());
  state.counters["ops"] = static_cast<double>(sm.model->op_count());
  const auto low = sm.model->lowered_stats();
  state.counters["low_nl"] = static_cast<double>(low.nonlinear_ops);
  state.counters["low_rows"] = static_cast<double>(low.rows + low.xdot_rows);
  state.counters["low_terms"] = static_cast<double>(low.terms);
}

void rhs_hand(benchmark::State& state, const bn::ModalContactParams& p) {
  bn::ModalContactRhs hand(p);
  auto x = bn::span_test_state(p);
  std::vector<double> dx(x.size());
  const long a0 = bn::allocation_count();
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    hand(x.data(), dx.data());
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
  set_alloc_counter(state, bn::allocation_count() - a0);
  state.counters["states"] = static_cast<double>(x.size());
}

void BM_Rhs_ContactA_Framework(benchmark::State& s) {
  auto m = bn::load_span(contact_a());
  rhs_framework(s, m);
}
void BM_Rhs_ContactA_RawExpression(benchmark::State& s) {
  auto m = bn::raw_span(contact_a());
  rhs_framework(s, m);
}
void BM_Rhs_ContactA_Hand(benchmark::State& s) { rhs_hand(s, bn::span_params(contact_a())); }
void BM_Rhs_Modal50x3_Framework(benchmark::State& s) {
  auto m = bn::load_span(contact_b());
  rhs_framework(s, m);
}
void BM_Rhs_Modal50x3_Hand(benchmark::State& s) { rhs_hand(s, bn::span_params(contact_b())); }
void BM_Rhs_ContactA_Codegen(benchmark::State& s) {
  auto m = bn::load_span(contact_a());
  rhs_framework(s, m, true);
}
void BM_Rhs_Modal50x3_Codegen(benchmark::State& s) {
  auto m = bn::load_span(contact_b());
  rhs_framework(s, m, true);
}
BENCHMARK(BM_Rhs_ContactA_Framework)->Name("Rhs/contact5/framework");
BENCHMARK(BM_Rhs_ContactA_Codegen)->Name("Rhs/contact5/codegen");
BENCHMARK(BM_Rhs_Modal50x3_Codegen)->Name("Rhs/modal50x3/codegen");
BENCHMARK(BM_Rhs_ContactA_RawExpression)->Name("Rhs/contact5/framework_raw_expressionlaw");
BENCHMARK(BM_Rhs_ContactA_Hand)->Name("Rhs/contact5/hand");
BENCHMARK(BM_Rhs_Modal50x3_Framework)->Name("Rhs/modal50x3/framework");
BENCHMARK(BM_Rhs_Modal50x3_Hand)->Name("Rhs/modal50x3/hand");

std::vector<double> chain_state(std::size_t n) {
  std::vector<double> x(2 * n);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.37 * i);
  return x;
}

void rhs_chain(benchmark::State& state, bool codegen) {
  const auto n = static_cast<std::size_t>(state.range(0));
  db::CompileOptions o;
  o.energy_audit = false;
  auto m = db::CompiledModel::compile(bn::chain_graph(n), {}, o);
  if (codegen && !use_codegen(state, *m)) return;
  const auto perm = bn::chain_perm(*m, n);
  bn::ChainRhs hand{n, 1.0, 1e4};
  const auto xh = chain_state(n);
  const double diff = bn::compare_rhs(*m, hand, perm, xh);
  if (diff > 1e-12) fail(state, "framework and hand-written chain differ: rel " + std::to_string(diff));
  std::vector<double> x(m->state_size()), dx(m->state_size());
  for (std::size_t i = 0; i < xh.size(); ++i) x[perm[i]] = xh[i];
  const long a0 = bn::allocation_count();
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    m->derivatives(0.0, x.data(), dx.data());
    benchmark::ClobberMemory();
  }
  set_alloc_counter(state, bn::allocation_count() - a0);
  state.counters["elements"] = static_cast<double>(m->topology().element_count());
  state.counters["ops"] = static_cast<double>(m->op_count());
  state.counters["low_rows"] = static_cast<double>(m->lowered_stats().rows + m->lowered_stats().xdot_rows);
  state.counters["low_terms"] = static_cast<double>(m->lowered_stats().terms);
  state.counters["ns_per_element"] =
      benchmark::Counter(static_cast<double>(m->topology().element_count()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_Rhs_Chain_Framework(benchmark::State& state) { rhs_chain(state, false); }
void BM_Rhs_Chain_Codegen(benchmark::State& state) { rhs_chain(state, true); }
void BM_Rhs_Chain_Hand(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  bn::ChainRhs hand{n, 1.0, 1e4};
  auto x = chain_state(n);
  std::vector<double> dx(x.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    hand(x.data(), dx.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Rhs_Chain_Framework)->Name("Rhs/chain/framework")->Arg(1000);
BENCHMARK(BM_Rhs_Chain_Hand)->Name("Rhs/chain/hand")->Arg(1000);
BENCHMARK(BM_Rhs_Chain_Codegen)->Name("Rhs/chain/codegen")->Arg(1000);

// ---- 2. allocations per integrator step ---------------------------------------------------------

struct RunStats {
  db::RunOutcome out;
  long allocs = 0;
};

RunStats run_framework(db::CompiledModel& m, const std::string& method, double t_end, bool events,
                       std::vector<double>& buf, std::size_t iw, const std::atomic<bool>* interrupt = nullptr) {
  db::IntegratorSettings s;
  s.method = method;
  s.accuracy = kAccuracy;
  s.t_end = t_end;
  s.dt_out = kDtOut;
  s.localize_events = events;
  const std::size_t n_out = static_cast<std::size_t>(db::output_interval_count(s)) + 1;
  if (buf.size() < n_out) buf.assign(n_out, 0.0);
  std::size_t k = 0;
  double* b = buf.data();
  const db::Observer obs = [&k, b, iw, n_out](double, const double* x) {
    if (k < n_out) b[k++] = x[iw];
    return true;
  };
  const long a0 = bn::allocation_count();
  RunStats r;
  r.out = db::integrate(m, s, obs, interrupt);
  r.allocs = bn::allocation_count() - a0;
  return r;
}

void BM_AllocStep(benchmark::State& state, const std::string& method) {
  auto sm = bn::load_span(contact_a());
  const std::size_t iw = sm.perm[2 * 5];
  std::vector<double> buf;
  const double T1 = g_smoke ? 0.1 : 1.0;
  RunStats r1, r2;
  for (auto _ : state) {
    r1 = run_framework(*sm.model, method, T1, true, buf, iw);
    r2 = run_framework(*sm.model, method, 2 * T1, true, buf, iw);
  }
  const double ds = static_cast<double>(r2.out.stats.steps - r1.out.stats.steps);
  const double de = static_cast<double>(r2.out.stats.rhs_evaluations - r1.out.stats.rhs_evaluations);
  const double da = static_cast<double>(r2.allocs - r1.allocs);
  state.counters["allocs_per_step"] = da / ds;
  state.counters["allocs_per_rhs"] = da / de;
  state.counters["allocs_setup"] = static_cast<double>(r1.allocs) - da / ds * static_cast<double>(r1.out.stats.steps);
  state.counters["events_per_s"] = static_cast<double>(r2.out.stats.events - r1.out.stats.events) / T1;
}
BENCHMARK_CAPTURE(BM_AllocStep, rk_merson, std::string("rk-merson"))
    ->Name("AllocStep/rk-merson")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AllocStep, dopri5, std::string("dopri5"))
    ->Name("AllocStep/dopri5")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AllocStep, cvode_adams, std::string("cvode-adams"))
    ->Name("AllocStep/cvode-adams")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// ---- 3. whole runs -----------------------------------------------------------------------------

void run_counters(benchmark::State& state, long steps, long rhs, long events, double checksum) {
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs"] = static_cast<double>(rhs);
  state.counters["events"] = static_cast<double>(events);
  state.counters["w_end"] = checksum;
}

void BM_Run_Framework(benchmark::State& state, const std::string& method, bool events, bool audit,
                      bool codegen = false) {
  auto sm = bn::load_span(contact_a(), audit);
  if (codegen && !use_codegen(state, *sm.model)) return;
  const std::size_t iw = sm.perm[2 * 5];
  std::vector<double> buf;
  RunStats r;
  for (auto _ : state) r = run_framework(*sm.model, method, run_t_end(), events, buf, iw);
  if (r.out.reason != db::StopReason::Completed) fail(state, r.out.message);
  run_counters(state, r.out.stats.steps, r.out.stats.rhs_evaluations, r.out.stats.events, buf.back());
}
BENCHMARK_CAPTURE(BM_Run_Framework, rkm, std::string("rk-merson"), true, false)
    ->Name("Run/rk-merson/framework/events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run_Framework, rkm_noev, std::string("rk-merson"), false, false)
    ->Name("Run/rk-merson/framework/no_events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run_Framework, rkm_audit, std::string("rk-merson"), true, true)
    ->Name("Run/rk-merson/framework/events+audit")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run_Framework, dp5, std::string("dopri5"), true, false)
    ->Name("Run/dopri5/framework/events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run_Framework, dp5_noev, std::string("dopri5"), false, false)
    ->Name("Run/dopri5/framework/no_events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run_Framework, dp5_cg, std::string("dopri5"), true, false, true)
    ->Name("Run/dopri5/codegen/events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run_Framework, dp5_noev_cg, std::string("dopri5"), false, false, true)
    ->Name("Run/dopri5/codegen/no_events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// First-run cost of --codegen (generate, compile in a child process, load) and a cached load (the
// object is in the cache folder, no run holds it): wall time, since the compiler is another process.
std::unique_ptr<db::CompiledModel> codegen_bench_model(int which) {
  if (which == 2) {
    db::CompileOptions o;
    o.energy_audit = false;
    return db::CompiledModel::compile(bn::chain_graph(1000), {}, o);
  }
  return bn::load_span(which == 0 ? contact_a() : contact_b()).model;
}

void BM_Codegen_Enable(benchmark::State& state, int which, bool cached) {
  db::CodegenOptions co;
  co.cache_dir = bench_cache_dir() + (cached ? "/cached" : "/fresh");
  if (cached) db::enable_codegen(*codegen_bench_model(which), co);  // fills the cache
  db::codegen_release_unused();
  for (auto _ : state) {
    state.PauseTiming();
    auto m = codegen_bench_model(which);
    if (!cached) std::filesystem::remove_all(co.cache_dir);
    state.ResumeTiming();
    const auto r = db::enable_codegen(*m, co);
    state.PauseTiming();
    if (!r.active) fail(state, "codegen: " + r.note);
    if (cached && r.compiled) fail(state, "codegen: a cached load compiled");
    state.counters["terms"] = static_cast<double>(m->lowered_term_count());
    m.reset();
    db::codegen_release_unused();  // unloads the object: the next iteration loads it from the cache file again
    state.ResumeTiming();
  }
}
BENCHMARK_CAPTURE(BM_Codegen_Enable, contact5_compile, 0, false)
    ->Name("Codegen/compile/contact5")
    ->Iterations(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Codegen_Enable, modal50x3_compile, 1, false)
    ->Name("Codegen/compile/modal50x3")
    ->Iterations(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Codegen_Enable, chain_compile, 2, false)
    ->Name("Codegen/compile/chain/1000")
    ->Iterations(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Codegen_Enable, contact5_cached, 0, true)
    ->Name("Codegen/cached/contact5")
    ->Iterations(10)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Codegen_Enable, modal50x3_cached, 1, true)
    ->Name("Codegen/cached/modal50x3")
    ->Iterations(10)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Codegen_Enable, chain_cached, 2, true)
    ->Name("Codegen/cached/chain/1000")
    ->Iterations(10)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Run_HandSimbody(benchmark::State& state, bool events) {
  const auto p = bn::span_params(contact_a());
  const std::size_t n_out = static_cast<std::size_t>(std::llround(run_t_end() / kDtOut)) + 1;
  std::vector<double> buf(n_out);
  bn::HandRunResult r;
  for (auto _ : state) r = bn::run_hand_simbody(p, run_t_end(), kDtOut, kAccuracy, events, buf.data(), n_out);
  run_counters(state, r.steps, r.rhs, r.events, buf.back());
}
BENCHMARK_CAPTURE(BM_Run_HandSimbody, ev, true)
    ->Name("Run/rk-merson/hand_simbody/events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run_HandSimbody, noev, false)
    ->Name("Run/rk-merson/hand_simbody/no_events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

void BM_Run_HandOdeint(benchmark::State& state) {
  namespace odeint = boost::numeric::odeint;
  using Vec = std::vector<double>;
  const auto p = bn::span_params(contact_a());
  const std::size_t n_out = static_cast<std::size_t>(std::llround(run_t_end() / kDtOut)) + 1;
  std::vector<double> times(n_out), buf(n_out);
  for (std::size_t k = 0; k < n_out; ++k) times[k] = static_cast<double>(k) * kDtOut;
  times.back() = run_t_end();
  long steps = 0, rhs = 0;
  for (auto _ : state) {
    bn::ModalContactRhs f(p);
    rhs = 0;
    auto sys = [&f, &rhs](const Vec& x, Vec& dx, double) {
      ++rhs;
      f(x.data(), dx.data());
    };
    Vec x = p.x0;
    std::size_t k = 0;
    const std::size_t iw = 2 * p.modes;
    auto obs = [&](const Vec& xs, double) { buf[k++] = xs[iw]; };
    auto stepper = odeint::make_dense_output(kAccuracy, kAccuracy, odeint::runge_kutta_dopri5<Vec>());
    steps = static_cast<long>(odeint::integrate_times(stepper, sys, x, times.begin(), times.end(), 1e-4, obs));
  }
  run_counters(state, steps, rhs, 0, buf.back());
}
BENCHMARK(BM_Run_HandOdeint)->Name("Run/dopri5/hand_odeint/no_events")->Iterations(1)->Unit(benchmark::kMillisecond);

// The hand-written contact RHS as an OdeSystem: the framework's integrator driver (sim/) on exactly
// the f of BM_Run_HandOdeint, so driver cost and step control are measured apart from the RHS.
class HandSpanSystem final : public db::OdeSystem {
 public:
  explicit HandSpanSystem(const bn::ModalContactParams& p) : p_(p), f_(p) {}
  std::size_t state_size() const override { return p_.size(); }
  void initial_state(double* x) const override { std::copy(p_.x0.begin(), p_.x0.end(), x); }
  void derivatives(double, const double* x, double* xdot) override { f_(x, xdot); }

 private:
  bn::ModalContactParams p_;
  bn::ModalContactRhs f_;
};

void BM_Run_DriverOnHandRhs(benchmark::State& state) {
  const auto p = bn::span_params(contact_a());
  HandSpanSystem sys(p);
  std::vector<double> buf;
  const std::size_t iw = 2 * p.modes;
  RunStats r;
  for (auto _ : state) {
    db::IntegratorSettings s;
    s.method = "dopri5";
    s.accuracy = kAccuracy;
    s.t_end = run_t_end();
    s.dt_out = kDtOut;
    s.localize_events = false;
    s.initial_step = 1e-4;  // as BM_Run_HandOdeint
    const std::size_t n_out = static_cast<std::size_t>(db::output_interval_count(s)) + 1;
    buf.assign(n_out, 0.0);
    std::size_t k = 0;
    double* b = buf.data();
    const db::Observer obs = [&k, b, iw, n_out](double, const double* x) {
      if (k < n_out) b[k++] = x[iw];
      return true;
    };
    r.out = db::integrate(sys, s, obs);
  }
  if (r.out.reason != db::StopReason::Completed) fail(state, r.out.message);
  run_counters(state, r.out.stats.steps, r.out.stats.rhs_evaluations, 0, buf.back());
}
// odeint's driver on the hand-written f behind the OdeSystem virtual call (as sim/ calls it): what the
// call that cannot be inlined into the stepper costs.
void BM_Run_OdeintVirtualHand(benchmark::State& state) {
  namespace odeint = boost::numeric::odeint;
  using Vec = std::vector<double>;
  const auto p = bn::span_params(contact_a());
  HandSpanSystem hs(p);
  db::OdeSystem& os = hs;
  const std::size_t n_out = static_cast<std::size_t>(std::llround(run_t_end() / kDtOut)) + 1;
  std::vector<double> times(n_out), buf(n_out);
  for (std::size_t k = 0; k < n_out; ++k) times[k] = static_cast<double>(k) * kDtOut;
  times.back() = run_t_end();
  long steps = 0, rhs = 0;
  for (auto _ : state) {
    rhs = 0;
    auto sys = [&os, &rhs](const Vec& x, Vec& dx, double t) {
      ++rhs;
      os.derivatives(t, x.data(), dx.data());
    };
    Vec x = p.x0;
    std::size_t k = 0;
    const std::size_t iw = 2 * p.modes;
    auto obs = [&](const Vec& xs, double) { buf[k++] = xs[iw]; };
    auto stepper = odeint::make_dense_output(kAccuracy, kAccuracy, odeint::runge_kutta_dopri5<Vec>());
    steps = static_cast<long>(odeint::integrate_times(stepper, sys, x, times.begin(), times.end(), 1e-4, obs));
  }
  run_counters(state, steps, rhs, 0, buf.back());
}
BENCHMARK(BM_Run_OdeintVirtualHand)
    ->Name("Run/dopri5/odeint_virtual_hand/no_events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Run_DriverOnHandRhs)
    ->Name("Run/dopri5/driver_on_hand_rhs/no_events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// odeint's own dense-output driver (as BM_Run_HandOdeint) on the generated RHS of the framework.
void BM_Run_OdeintOnCodegen(benchmark::State& state) {
  namespace odeint = boost::numeric::odeint;
  using Vec = std::vector<double>;
  auto sm = bn::load_span(contact_a());
  if (!use_codegen(state, *sm.model)) return;
  const std::size_t n_out = static_cast<std::size_t>(std::llround(run_t_end() / kDtOut)) + 1;
  std::vector<double> times(n_out), buf(n_out);
  for (std::size_t k = 0; k < n_out; ++k) times[k] = static_cast<double>(k) * kDtOut;
  times.back() = run_t_end();
  const std::size_t iw = sm.perm[2 * 5];
  long steps = 0, rhs = 0;
  for (auto _ : state) {
    rhs = 0;
    auto sys = [&sm, &rhs](const Vec& x, Vec& dx, double t) {
      ++rhs;
      sm.model->derivatives(t, x.data(), dx.data());
    };
    Vec x(sm.model->state_size());
    sm.model->initial_state(x.data());
    std::size_t k = 0;
    auto obs = [&](const Vec& xs, double) { buf[k++] = xs[iw]; };
    auto stepper = odeint::make_dense_output(kAccuracy, kAccuracy, odeint::runge_kutta_dopri5<Vec>());
    steps = static_cast<long>(odeint::integrate_times(stepper, sys, x, times.begin(), times.end(), 1e-4, obs));
  }
  run_counters(state, steps, rhs, 0, buf.back());
}
BENCHMARK(BM_Run_OdeintOnCodegen)
    ->Name("Run/dopri5/odeint_on_codegen/no_events")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// ---- 3b. whole runs over an ensemble of initial amplitudes --------------------------------------
// One 100 s contact run is one chaotic trajectory: ~15 impacts per second make the step count depend on
// the round-off of f (odeint's own driver takes 141,204 steps on the hand-written f and 153,816 on the
// generated f, which equals it to 1e-12 but sums in another order). A single run therefore compares two
// different trajectories. Here every member of an ensemble of initial amplitudes (2.9 c .. 3.1 c) is
// run by each contender, and whole-run CPU times and step counts are compared as ensemble means:
// the same trajectory statistics for every contender. Each run is an honest whole run (the model build
// and the codegen load are outside the timed region, the run's set-up and every output are inside);
// the contenders run interleaved member by member so that load drift hits them alike.

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::size_t ensemble_size() { return g_smoke ? 2 : 32; }
bn::SpanSpec ensemble_member(std::size_t k, std::size_t size) {
  bn::SpanSpec s = contact_a();
  s.eta0 = s.clearance * (2.9 + 0.2 * static_cast<double>(k) / static_cast<double>(std::max<std::size_t>(1, size - 1)));
  return s;
}

struct HandOdeintRun {
  long steps = 0, rhs = 0;
  std::vector<double> w;  // w at every output time
};
// odeint's dense-output dopri5 through integrate_times with the inlined hand-written f (as Run/dopri5/hand_odeint).
HandOdeintRun hand_odeint_run(const bn::ModalContactParams& p, double t_end) {
  namespace odeint = boost::numeric::odeint;
  using Vec = std::vector<double>;
  const std::size_t n_out = static_cast<std::size_t>(std::llround(t_end / kDtOut)) + 1;
  std::vector<double> times(n_out);
  for (std::size_t k = 0; k < n_out; ++k) times[k] = static_cast<double>(k) * kDtOut;
  times.back() = t_end;
  HandOdeintRun r;
  r.w.assign(n_out, 0.0);
  bn::ModalContactRhs f(p);
  auto sys = [&f, &r](const Vec& x, Vec& dx, double) {
    ++r.rhs;
    f(x.data(), dx.data());
  };
  Vec x = p.x0;
  std::size_t k = 0;
  const std::size_t iw = 2 * p.modes;
  auto obs = [&](const Vec& xs, double) { r.w[k++] = xs[iw]; };
  auto stepper = odeint::make_dense_output(kAccuracy, kAccuracy, odeint::runge_kutta_dopri5<Vec>());
  r.steps = static_cast<long>(odeint::integrate_times(stepper, sys, x, times.begin(), times.end(), 1e-4, obs));
  return r;
}

// sim/'s driver (db::integrate, dopri5, no event localisation) with w recorded at every output.
db::RunOutcome driver_run(db::OdeSystem& sys, double t_end, double initial_step, std::size_t iw,
                          std::vector<double>& w) {
  db::IntegratorSettings s;
  s.method = "dopri5";
  s.accuracy = kAccuracy;
  s.t_end = t_end;
  s.dt_out = kDtOut;
  s.localize_events = false;
  s.initial_step = initial_step;
  const std::size_t n_out = static_cast<std::size_t>(db::output_interval_count(s)) + 1;
  w.assign(n_out, 0.0);
  std::size_t k = 0;
  double* b = w.data();
  const db::Observer obs = [&k, b, iw, n_out](double, const double* x) {
    if (k < n_out) b[k++] = x[iw];
    return true;
  };
  return db::integrate(sys, s, obs);
}

struct EnsembleTally {
  double cpu = 0, cpu_sq = 0, steps = 0, steps_sq = 0;
  void add(double seconds, long n) {
    cpu += seconds;
    cpu_sq += seconds * seconds;
    steps += static_cast<double>(n);
    steps_sq += static_cast<double>(n) * static_cast<double>(n);
  }
  // Mean and standard error of the mean step count over `size` members.
  double mean_steps(std::size_t size) const { return steps / static_cast<double>(size); }
  double steps_sem(std::size_t size) const { return sem(steps, steps_sq, size); }
  double cpu_sem(std::size_t size) const { return sem(cpu, cpu_sq, size); }
  static double sem(double sum, double sum_sq, std::size_t size) {
    const double N = static_cast<double>(size), mean = sum / N;
    if (size < 2) return 0;
    return std::sqrt(std::max(0.0, (sum_sq / N - mean * mean) * N / (N - 1)) / N);
  }
};

// Contenders: hand = odeint's driver on the inlined hand-written f (initial step 1e-4); driver_on_hand =
// sim/'s driver on the same f and initial step (must take exactly the hand run's steps); codegen and
// framework = what `drillbond simulate` runs (generated / interpreted f, the driver's own initial step).
void BM_Ensemble(benchmark::State& state) {
  const std::size_t size = ensemble_size();
  EnsembleTally hand, driver_hand, codegen, framework;
  std::vector<double> w;
  for (auto _ : state) {
    hand = driver_hand = codegen = framework = {};
    for (std::size_t k = 0; k < size; ++k) {
      const bn::SpanSpec spec = ensemble_member(k, size);
      auto gen = bn::load_span(spec);
      if (!use_codegen(state, *gen.model)) return;
      auto interp = bn::load_span(spec);
      HandSpanSystem hs(gen.params);
      const std::size_t iw = gen.perm[2 * spec.modes];

      double t0 = thread_cpu_seconds();
      const HandOdeintRun h = hand_odeint_run(gen.params, run_t_end());
      hand.add(thread_cpu_seconds() - t0, h.steps);

      t0 = thread_cpu_seconds();
      const auto dh = driver_run(hs, run_t_end(), 1e-4, 2 * spec.modes, w);
      driver_hand.add(thread_cpu_seconds() - t0, dh.stats.steps);
      if (dh.stats.steps != h.steps || w.back() != h.w.back())
        return fail(state,
                    "sim/'s driver on the hand-written f left odeint's steps (member " + std::to_string(k) + ")");

      t0 = thread_cpu_seconds();
      const auto cg = driver_run(*gen.model, run_t_end(), 0, iw, w);
      codegen.add(thread_cpu_seconds() - t0, cg.stats.steps);

      t0 = thread_cpu_seconds();
      const auto fw = driver_run(*interp.model, run_t_end(), 0, iw, w);
      framework.add(thread_cpu_seconds() - t0, fw.stats.steps);
      for (const auto* o : {&dh, &cg, &fw})
        if (o->reason != db::StopReason::Completed) return fail(state, o->message);
    }
  }
  const double N = static_cast<double>(size);
  state.counters["members"] = N;
  state.counters["hand_ms"] = 1e3 * hand.cpu / N;
  state.counters["hand_ms_sem"] = 1e3 * hand.cpu_sem(size);
  state.counters["codegen_ms_sem"] = 1e3 * codegen.cpu_sem(size);
  state.counters["driver_on_hand_ms"] = 1e3 * driver_hand.cpu / N;
  state.counters["codegen_ms"] = 1e3 * codegen.cpu / N;
  state.counters["framework_ms"] = 1e3 * framework.cpu / N;
  state.counters["codegen_over_hand"] = codegen.cpu / hand.cpu;
  state.counters["framework_over_hand"] = framework.cpu / hand.cpu;
  state.counters["driver_on_hand_over_hand"] = driver_hand.cpu / hand.cpu;
  state.counters["hand_steps"] = hand.mean_steps(size);
  state.counters["hand_steps_sem"] = hand.steps_sem(size);
  state.counters["codegen_steps"] = codegen.mean_steps(size);
  state.counters["codegen_steps_sem"] = codegen.steps_sem(size);
  state.counters["framework_steps"] = framework.mean_steps(size);
  state.counters["framework_steps_sem"] = framework.steps_sem(size);
  state.counters["codegen_us_per_step_over_hand"] = (codegen.cpu / codegen.steps) / (hand.cpu / hand.steps);
}
BENCHMARK(BM_Ensemble)->Name("Ensemble/dopri5/contact5")->Iterations(1)->Unit(benchmark::kMillisecond);

// Where the trajectories of the hand-written and the generated f part: sim/'s driver on the generated f
// with the hand run's initial step (1e-4) against odeint on the hand-written f, same initial state.
// t_split is the first output time where w differs by more than 1e-3 of the clearance; the step counts
// up to half of it (steps_*_before) agree if the step control is the same and only round-off differs.
void BM_Divergence(benchmark::State& state) {
  auto gen = bn::load_span(contact_a());
  if (!use_codegen(state, *gen.model)) return;
  const std::size_t iw = gen.perm[2 * 5];
  const double tol = 1e-3 * contact_a().clearance;
  double t_split = run_t_end(), max_diff_before = 0;
  long hand_before = 0, gen_before = 0, first_diff_k = -1;
  std::vector<double> w;
  for (auto _ : state) {
    const HandOdeintRun h = hand_odeint_run(gen.params, run_t_end());
    driver_run(*gen.model, run_t_end(), 1e-4, iw, w);
    for (std::size_t k = 0; k < w.size() && k < h.w.size(); ++k) {
      if (first_diff_k < 0 && w[k] != h.w[k]) first_diff_k = static_cast<long>(k);
      if (std::fabs(w[k] - h.w[k]) > tol) {
        t_split = static_cast<double>(k) * kDtOut;
        break;
      }
    }
    const double t_before = std::max(kDtOut, std::floor(0.5 * t_split / kDtOut) * kDtOut);
    const HandOdeintRun hb = hand_odeint_run(gen.params, t_before);
    const auto gb = driver_run(*gen.model, t_before, 1e-4, iw, w);
    hand_before = hb.steps;
    gen_before = gb.stats.steps;
    for (std::size_t k = 0; k < w.size() && k < hb.w.size(); ++k)
      max_diff_before = std::max(max_diff_before, std::fabs(w[k] - hb.w[k]));
  }
  state.counters["t_first_difference"] = first_diff_k < 0 ? -1.0 : static_cast<double>(first_diff_k) * kDtOut;
  state.counters["t_split"] = t_split;
  state.counters["steps_hand_before"] = static_cast<double>(hand_before);
  state.counters["steps_codegen_before"] = static_cast<double>(gen_before);
  state.counters["max_w_diff_before"] = max_diff_before;
}
BENCHMARK(BM_Divergence)->Name("Divergence/dopri5/contact5")->Iterations(1)->Unit(benchmark::kMillisecond);

// ---- 5. integrator catalog ---------------------------------------------------------------------

const std::vector<double>& catalog_reference() {
  static std::vector<double> ref = [] {
    auto sm = bn::load_span(contact_a());
    auto r = [&] {
      db::IntegratorSettings st;
      st.method = "rk-merson";
      st.accuracy = 1e-11;
      st.t_end = catalog_t_end();
      st.dt_out = kDtOut;
      const std::size_t iw = sm.perm[10];
      std::vector<double> out;
      const db::Observer obs = [&out, iw](double, const double* x) {
        out.push_back(x[iw]);
        return true;
      };
      db::integrate(*sm.model, st, obs);
      return out;
    }();
    return r;
  }();
  return ref;
}

void BM_Catalog(benchmark::State& state, const std::string& method, bool events) {
  auto sm = bn::load_span(contact_a());
  const std::size_t iw = sm.perm[10];
  const auto& ref = catalog_reference();
  std::vector<double> buf;
  RunStats r;
  for (auto _ : state) {
    std::atomic<bool> stop{false};
    std::atomic<bool> done{false};
    std::thread watchdog([&] {
      const auto t0 = std::chrono::steady_clock::now();
      while (!done.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > kCatalogTimeout) stop = true;
      }
    });
    r = run_framework(*sm.model, method, catalog_t_end(), events, buf, iw, &stop);
    done = true;
    watchdog.join();
  }
  double err = 0;
  const bool completed = r.out.reason == db::StopReason::Completed;
  if (completed)
    for (std::size_t k = 0; k < ref.size() && k < buf.size(); ++k) err = std::max(err, std::fabs(buf[k] - ref[k]));
  run_counters(state, r.out.stats.steps, r.out.stats.rhs_evaluations, r.out.stats.events, completed ? buf.back() : NAN);
  state.counters["failed"] = static_cast<double>(r.out.stats.failed_steps);
  state.counters["completed"] = completed ? 1 : 0;
  state.counters["max_err_w"] = completed ? err : NAN;
  state.counters["t_stop"] = r.out.t_stop;
}

// ---- 4. scaling ----------------------------------------------------------------------------------

std::size_t cells_for(std::size_t elements) { return std::max<std::size_t>(1, (elements + 1) / 4); }

void BM_Build(benchmark::State& state) {
  const std::size_t n = cells_for(static_cast<std::size_t>(state.range(0)));
  std::size_t elements = 0;
  double t_graph = 0, t_compile = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto g = bn::chain_graph(n);
    const auto t1 = std::chrono::steady_clock::now();
    elements = g.element_count();
    db::CompileOptions o;
    o.energy_audit = false;
    auto m = db::CompiledModel::compile(std::move(g), {}, o);
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(m.get());
    t_graph += std::chrono::duration<double>(t1 - t0).count();
    t_compile += std::chrono::duration<double>(t2 - t1).count();
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["elements"] = static_cast<double>(elements);
  state.counters["graph_us_per_element"] = 1e6 * t_graph / it / static_cast<double>(elements);
  state.counters["compile_us_per_element"] = 1e6 * t_compile / it / static_cast<double>(elements);
}
BENCHMARK(BM_Build)->Name("Build/chain")->RangeMultiplier(10)->Range(10, 100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rhs_Chain_Framework)
    ->Name("ChainRhs/framework")
    ->RangeMultiplier(10)
    ->Range(10, 10000);  // N masses = 4N elements
BENCHMARK(BM_Rhs_Chain_Hand)->Name("ChainRhs/hand")->RangeMultiplier(10)->Range(10, 10000);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  static char min_time[] = "--benchmark_min_time=0";
  if (argc > 1 && std::strcmp(argv[1], "--smoke") == 0) {
    g_smoke = true;
    args.erase(args.begin() + 1);
    args.push_back(min_time);
  }
  for (const auto& info : db::integrator_catalog())
    for (bool ev : {true, false})
      benchmark::RegisterBenchmark(("Catalog/" + info.name + (ev ? "/events" : "/no_events")).c_str(),
                                   [name = info.name, ev](benchmark::State& s) { BM_Catalog(s, name, ev); })
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  std::filesystem::remove_all(bench_cache_dir(), ec);
  return g_failed ? 1 : 0;
}
