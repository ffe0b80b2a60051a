// Output samples from the probe program (CompiledProgram::calc_outputs, compiler/lowering.cc): only
// the slice of the lowered program that the probes read runs at a sample. Probe values against closed
// forms at given states (spring force k q, mass flow p / m, damper power e f, junction sums), the
// size of the slice on a model of two uncoupled oscillators (a probe of one never runs the other's
// laws), samples after the RHS ran at another state, and the fallback for an output that reads a slot
// it never looked up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "builders.h"
#include "compiler/compiled_model.h"

namespace drillbond {
namespace {
using testing::cst;
using testing::expr;
using testing::lin;
using testing::make;

constexpr double kForce1 = 2.0, kMass1 = 2.0, kStiffness1 = 40.0, kCubic1 = 0.3;
constexpr double kForce2 = -1.0, kMass2 = 0.5, kStiffness2 = 9.0, kCubic2 = 0.5;

// Two oscillators that share nothing: Se_i - 1_i - {I m_i, C k_i (linear), R d_i (e = c_i f^3)}.
// States in order q/p: (p1, q1, p2, q2) as the compiler numbers them; the tests look them up.
BondGraph two_oscillators() {
  BondGraph g;
  g.add_element(make("F1", ElementKind::Se, cst(kForce1)));
  g.add_element(make("m1", ElementKind::I, lin(1.0 / kMass1, true)));
  g.add_element(make("k1", ElementKind::C, lin(kStiffness1)));
  g.add_element(make("d1", ElementKind::R, expr("0.3*f^3", "f")));
  g.add_element(make("j1", ElementKind::One));
  g.add_element(make("F2", ElementKind::Se, cst(kForce2)));
  g.add_element(make("m2", ElementKind::I, lin(1.0 / kMass2, true)));
  g.add_element(make("k2", ElementKind::C, lin(kStiffness2)));
  g.add_element(make("d2", ElementKind::R, expr("0.5*f^3", "f")));
  g.add_element(make("j2", ElementKind::One));
  for (const char* s : {"1", "2"}) {
    const std::string j = std::string("j") + s;
    g.add_bond(std::string("F") + s, j);
    g.add_bond(j, std::string("m") + s);
    g.add_bond(j, std::string("k") + s);
    g.add_bond(j, std::string("d") + s);
  }
  return g;
}

ProbeSpec probe(const std::string& name, ProbeQuantity q, const std::string& element) {
  ProbeSpec p;
  p.name = name;
  p.quantity = q;
  p.element = element;
  return p;
}
ProbeSpec custom(const std::string& name, std::shared_ptr<OutputFunction> f) {
  ProbeSpec p;
  p.name = name;
  p.quantity = ProbeQuantity::Custom;
  p.custom = std::move(f);
  return p;
}

// The largest |e_d2| seen over the samples (per-run state), from the slot it looks up.
class PeakDamperForce final : public OutputFunction {
 public:
  void bind(const ModelLayout& layout) override { slot_ = layout.effort_slot("d2"); }
  std::unique_ptr<OutputState> make_state() const override { return std::make_unique<Peak>(); }
  void observe(const RunView& run) const override {
    auto& s = static_cast<Peak&>(*run.state);
    s.peak = std::max(s.peak, std::fabs(run.vars[slot_]));
  }
  double value(const RunView& run) const override { return static_cast<const Peak&>(*run.state).peak; }

 private:
  struct Peak final : OutputState {
    double peak = 0;
  };
  std::size_t slot_ = 0;
};

// Reads a slot by its number, without looking it up (what `reads_only_looked_up_slots` is for).
class RawSlotOutput final : public OutputFunction {
 public:
  RawSlotOutput(std::size_t slot, bool declares) : slot_(slot), declares_(declares) {}
  void bind(const ModelLayout&) override {}
  double value(const RunView& run) const override { return run.vars[slot_]; }
  bool reads_only_looked_up_slots() const override { return declares_; }

 private:
  std::size_t slot_;
  bool declares_;
};

struct Oscillators {
  std::unique_ptr<CompiledModel> model;
  std::vector<double> x;
  // Sets the states of oscillator 1 to (q1, p1) and of oscillator 2 to (q2, p2).
  void set(double q1, double p1, double q2, double p2) {
    const ModelLayout layout(*model);
    x[layout.state_index("k1")] = q1;
    x[layout.state_index("m1")] = p1;
    x[layout.state_index("k2")] = q2;
    x[layout.state_index("m2")] = p2;
  }
  std::vector<double> sample(double t = 0.0) {
    std::vector<double> out(model->probe_count());
    model->sample_outputs(t, x.data(), out.data());
    return out;
  }
};

Oscillators compile(std::vector<ProbeSpec> probes) {
  Oscillators o;
  o.model = CompiledModel::compile(two_oscillators(), std::move(probes));
  o.x.assign(o.model->state_size(), 0.0);
  return o;
}

double damper1(double f) { return kCubic1 * f * f * f; }
double damper2(double f) { return kCubic2 * f * f * f; }

TEST(ProbeProgram, ProbesEqualTheirClosedFormsAtGivenStates) {
  auto o = compile({probe("spring1", ProbeQuantity::Effort, "k1"), probe("speed1", ProbeQuantity::Flow, "m1"),
                    probe("damper_power1", ProbeQuantity::Power, "d1"),
                    probe("mass_force1", ProbeQuantity::Effort, "m1"), probe("q2", ProbeQuantity::State, "k2")});
  for (const double q1 : {0.2, -0.05}) {
    for (const double p1 : {1.5, -0.7}) {
      o.set(q1, p1, 0.125, 3.0);
      const auto y = o.sample();
      const double f1 = p1 / kMass1;
      EXPECT_NEAR(y[0], kStiffness1 * q1, 1e-14) << "spring force k q";
      EXPECT_NEAR(y[1], f1, 1e-15) << "mass flow p / m";
      EXPECT_NEAR(y[2], damper1(f1) * f1, 1e-14) << "damper power e f = c f^4";
      // The mass's effort is what the 1-junction leaves for it: F - k q - c f^3.
      EXPECT_NEAR(y[3], kForce1 - kStiffness1 * q1 - damper1(f1), 1e-13);
      EXPECT_EQ(y[4], 0.125);
    }
  }
}

TEST(ProbeProgram, ProbeOfOneOscillatorRunsOnlyWhatItReads) {
  // The lowered program runs both sources and both dampers (4 nonlinear ops). A probe of damper 1's
  // force needs its law alone; the mass's effort also needs the source (a constant law is an op).
  const auto all = compile({}).model->lowered_stats();
  EXPECT_EQ(all.nonlinear_ops, 4u);
  auto damper = compile({probe("d1", ProbeQuantity::Effort, "d1")});
  EXPECT_FALSE(damper.model->get_program().probe_program_stats().whole_op_program);
  EXPECT_EQ(damper.model->get_program().probe_program_stats().nonlinear_ops, 1u);
  auto mass = compile({probe("m1", ProbeQuantity::Effort, "m1")});
  EXPECT_EQ(mass.model->get_program().probe_program_stats().nonlinear_ops, 2u);
  // States only: nothing to run.
  auto states = compile({probe("q1", ProbeQuantity::State, "k1")});
  EXPECT_EQ(states.model->get_program().probe_program_stats().nonlinear_ops, 0u);
  EXPECT_EQ(states.model->get_program().probe_program_stats().rows, 0u);
}

TEST(ProbeProgram, SamplesAfterTheRhsRanElsewhereReadTheirOwnState) {
  // The RHS leaves every slot it computes at its own (t, x) in the run's vars; a sample at another
  // state must compute what it reads, never read those leftovers.
  auto o = compile({probe("d1", ProbeQuantity::Effort, "d1"), probe("m2", ProbeQuantity::Effort, "m2"),
                    custom("peak_d2", std::make_shared<PeakDamperForce>())});
  std::vector<double> elsewhere(o.x.size(), 0.0), xdot(o.x.size());
  const ModelLayout layout(*o.model);
  elsewhere[layout.state_index("m1")] = 10.0;
  elsewhere[layout.state_index("m2")] = -10.0;
  double peak = 0;
  for (const double p : {0.4, -1.2, 0.8}) {
    o.model->derivatives(0.0, elsewhere.data(), xdot.data());
    o.set(0.01, p, -0.02, 2 * p);
    const auto y = o.sample();
    const double f2 = 2 * p / kMass2;
    peak = std::max(peak, std::fabs(damper2(f2)));
    EXPECT_NEAR(y[0], damper1(p / kMass1), 1e-15);
    EXPECT_NEAR(y[1], kForce2 - kStiffness2 * -0.02 - damper2(f2), 1e-13);
    EXPECT_NEAR(y[2], peak, 1e-13) << "the custom output's slot is in the probe program";
  }
}

TEST(ProbeProgram, OutputReadingASlotItNeverLookedUpGetsTheWholeProgram) {
  // Damper 2's effort slot, found through a layout outside the probes' bind.
  const std::size_t e_d2 = ModelLayout(*compile({}).model).effort_slot("d2");
  auto declared = compile({probe("d1", ProbeQuantity::Effort, "d1"),
                           custom("raw", std::make_shared<RawSlotOutput>(e_d2, /*declares=*/false))});
  EXPECT_TRUE(declared.model->get_program().probe_program_stats().whole_op_program);
  declared.set(0.0, 0.3, 0.0, 0.6);
  EXPECT_NEAR(declared.sample()[1], damper2(0.6 / kMass2), 1e-15);
  // The same output claiming to read only what it looked up sees a slot no one computed (still 0):
  // the probe program runs damper 1's law and not damper 2's.
  auto claimed = compile({probe("d1", ProbeQuantity::Effort, "d1"),
                          custom("raw", std::make_shared<RawSlotOutput>(e_d2, /*declares=*/true))});
  claimed.set(0.0, 0.3, 0.0, 0.6);
  const auto y = claimed.sample();
  EXPECT_NEAR(y[0], damper1(0.3 / kMass1), 1e-15);
  EXPECT_EQ(y[1], 0.0);
}

}  // namespace
}  // namespace drillbond
