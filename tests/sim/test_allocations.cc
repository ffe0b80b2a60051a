// Counts heap allocations: a run must not allocate per step or per RHS evaluation in our code.
// The count for a long run must equal the count for a short run (setup is the same).
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "sim/integrator.h"
#include "test_systems.h"

namespace {
std::atomic<long> g_allocs{0};
}

void* operator new(std::size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace drillbond {
namespace {

long allocations_for(const std::string& method, double t_end) {
  test::BouncingMass sys;
  IntegratorSettings s;
  s.method = method;
  s.t_end = t_end;
  s.dt_out = 1e-3;
  s.accuracy = 1e-6;
  const long before = g_allocs.load();
  const RunOutcome r = integrate(sys, s, [](double, const double*) { return true; });
  const long after = g_allocs.load();
  EXPECT_EQ(r.reason, StopReason::Completed) << r.message;
  std::printf("[alloc] %-16s t_end %4.1f: %ld allocations, %ld steps, %ld events\n", method.c_str(), t_end,
              after - before, r.stats.steps, r.stats.events);
  return after - before;
}

// Our backends: allocations must not grow with the number of steps (ignoring events: the bouncing
// mass has the same number of contacts in [0, 0.4] and [0, 0.44] s -- none -- so compare runs without
// contacts first, then with contacts where each event restart must not allocate either).
TEST(Allocations, NoAllocationsPerStep) {
  for (const char* method : {"dopri5", "cash-karp54", "fehlberg78", "bulirsch-stoer", "cvode-bdf", "cvode-adams"}) {
    const long a_short = allocations_for(method, 0.2);
    const long a_long = allocations_for(method, 0.44);
    EXPECT_EQ(a_short, a_long) << method;
    const long a_events = allocations_for(method, 2.0);  // two contacts, four events
    EXPECT_EQ(a_short, a_events) << method;
  }
}

// Simbody allocates inside SimTK (not our code); we only report the numbers.
TEST(Allocations, SimbodyReportOnly) {
  for (const char* method : {"rk-merson", "cpodes-bdf"}) {
    const long a_short = allocations_for(method, 0.2);
    const long a_long = allocations_for(method, 0.44);
    std::printf("[alloc] %s: %ld extra allocations for the longer run\n", method, a_long - a_short);
  }
}

}  // namespace
}  // namespace drillbond
