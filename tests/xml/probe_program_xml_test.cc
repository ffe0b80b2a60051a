// Output samples from the probe program against the whole op program, along real runs of the
// project's models: single-span contact (wall force, impact counter), a three-span Bha with wall
// contact forces, the stick-slip model (sliding on the bit's switch), the coupled span (modulated
// shortening), and the bit-bounce model (depth-of-cut laws that read the state history). At every
// output time the run's variable slots are first filled with NaN, so a slot the probe program reads
// without computing it shows; the reference is the op program (calc_slots) of the same run at the
// same (t, x), with the same law copies, history and output state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "compiler/compiled_model.h"
#include "sim/integrator.h"
#include "xml/model_file.h"

namespace drillbond::xml {
namespace {

struct Comparison {
  RunOutcome outcome;
  std::size_t samples = 0, equal_bits = 0, values = 0;
  double worst = 0;          // max over probes of max |probe program - op program| / max |op program|
  std::vector<double> peak;  // per probe: max |value| over the run
  CompiledProgram::ProbeProgramStats probe_stats;
  CompiledProgram::LoweredStats lowered;
};

double reference_value(CompiledModel& m, std::size_t k, double t, const double* x, const double* v) {
  const ProbeSpec& p = m.probe(k);
  const ModelLayout layout(m);
  switch (p.quantity) {
    case ProbeQuantity::State: return x[layout.state_index(p.element)];
    case ProbeQuantity::Effort: return v[layout.effort_slot(p.element)];
    case ProbeQuantity::Flow: return v[layout.flow_slot(p.element)];
    case ProbeQuantity::Power: return v[layout.effort_slot(p.element)] * v[layout.flow_slot(p.element)];
    case ProbeQuantity::Custom: break;
  }
  // The output already observed this sample (sample_outputs); value() reads the same state.
  RunData& run = m.upd_run_data();
  return p.custom->value(RunView{t, x, v, run.output_state[k].get(), run.history.get()});
}

// A model of models/ with `extra_probes` (XML) added before its end.
BuiltModel load_model(const std::string& model, const std::string& extra_probes, const BuildOptions& options) {
  std::ifstream in(std::string(DRILLBOND_SOURCE_DIR) + "/models/" + model);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const auto end = xml.rfind("</model>");
  if (end == std::string::npos) throw std::runtime_error(model + ": no </model>");
  return load_string(xml.insert(end, extra_probes), options);
}

Comparison compare_along_a_run(const std::string& model, double t_end, const std::string& extra_probes = "",
                               const BuildOptions& options = {}) {
  auto built = load_model(model, extra_probes, options);
  CompiledModel& m = *built.model;
  IntegratorSettings s;
  s.method = built.simulation.integrator;
  s.accuracy = built.simulation.accuracy;
  s.max_step = built.simulation.max_step;
  s.localize_events = built.simulation.localize_events;
  s.t_end = t_end;
  s.dt_out = built.simulation.dt_out;
  Comparison c;
  c.probe_stats = m.get_program().probe_program_stats();
  c.lowered = m.lowered_stats();
  const std::size_t np = m.probe_count();
  std::vector<double> y(np), diff(np, 0.0);
  c.peak.assign(np, 0.0);
  c.outcome = integrate(m, s, [&](double t, const double* x) {
    auto& vars = m.upd_run_data().vars;
    std::fill(vars.begin(), vars.end(), std::numeric_limits<double>::quiet_NaN());
    m.sample_outputs(t, x, y.data());
    const double* v = m.calc_slots(t, x);
    for (std::size_t k = 0; k < np; ++k) {
      const double ref = reference_value(m, k, t, x, v);
      ++c.values;
      if (std::isnan(y[k]) || std::isnan(ref)) {
        diff[k] = std::numeric_limits<double>::infinity();
        continue;
      }
      c.equal_bits += y[k] == ref;
      diff[k] = std::max(diff[k], std::fabs(y[k] - ref));
      c.peak[k] = std::max(c.peak[k], std::fabs(ref));
    }
    ++c.samples;
    return true;
  });
  for (std::size_t k = 0; k < np; ++k)
    c.worst = std::max(c.worst, diff[k] == 0 ? 0.0 : diff[k] / std::max(c.peak[k], 1e-300));
  return c;
}

// The lowered program sums the terms of a folded linear combination in its own order, so a slot may
// differ from the op program's in the last bits; laws of it carry that on. 1e-12 of a probe's largest
// value leaves room for that and none for a wrong op (a missing one reads NaN, a wrong input is off
// by far more).
constexpr double kRounding = 1e-12;

void expect_equal_to_rounding(const Comparison& c, const std::string& model) {
  ASSERT_EQ(c.outcome.reason, StopReason::Completed) << model << ": " << c.outcome.message;
  EXPECT_GT(c.samples, 10u) << model;
  EXPECT_LE(c.worst, kRounding) << model << ": " << c.equal_bits << " of " << c.values << " values bit for bit";
  EXPECT_FALSE(c.probe_stats.whole_op_program) << model;
  std::printf(
      "%s: %zu samples, %zu of %zu values bit for bit, worst relative difference %.3g; probe program %zu "
      "nonlinear ops, %zu rows (lowered program %zu ops, %zu rows)\n",
      model.c_str(), c.samples, c.equal_bits, c.values, c.worst, c.probe_stats.nonlinear_ops, c.probe_stats.rows,
      c.lowered.nonlinear_ops, c.lowered.rows);
}

TEST(ProbeProgramXml, SingleSpanContactEqualsTheOpProgram) {
  const auto c = compare_along_a_run("single_span_contact.xml", 0.5);
  expect_equal_to_rounding(c, "single_span_contact");
  EXPECT_GT(c.peak[2], 0.0) << "the wall force probe saw contact";
  EXPECT_GT(c.peak[5], 0.0) << "the impact counter counted";
}

TEST(ProbeProgramXml, ThreeSpanBhaWithWallContactsEqualsTheOpProgram) {
  // The model's own probes read states only; the wall forces per plane and the friction power read
  // the contact fields' multi-port laws. Mode 1 starts at 0.08 m (A0), beyond the 0.054 m clearance.
  BuildOptions in_contact;
  in_contact.overrides = {{"A0", 0.08}};
  const auto c = compare_along_a_run("three_span_bha.xml", 0.3,
                                     R"(<probe name="Fx1" component="wall1" output="force_x"/>
    <probe name="Fy2" component="wall2" output="force_y"/>
    <probe name="P3" component="wall3" output="friction_power"/>)",
                                     in_contact);
  expect_equal_to_rounding(c, "three_span_bha");
  EXPECT_GT(c.probe_stats.nonlinear_ops, 0u);
  EXPECT_GT(c.peak[c.peak.size() - 3] + c.peak[c.peak.size() - 2], 0.0) << "a wall saw contact";
}

TEST(ProbeProgramXml, StickSlipWithSlidingEqualsTheOpProgram) {
  const auto c = compare_along_a_run("stick_slip.xml", 20.0);
  expect_equal_to_rounding(c, "stick_slip");
  EXPECT_FALSE(c.outcome.stats.sliding.empty()) << "the bit stuck (sliding on its switch) within the run";
}

TEST(ProbeProgramXml, CoupledSpanWithModulatedShorteningEqualsTheOpProgram) {
  // The modal mass's effort sums the modulated (MTF) shortening forces of the axial segments.
  const auto c = compare_along_a_run("coupled_span.xml", 0.5,
                                     R"(<probe name="e_mode1" element="span.mode1.mass" quantity="effort"/>
    <probe name="P_damping2" element="span.mode2.damping" quantity="power"/>)");
  expect_equal_to_rounding(c, "coupled_span");
  EXPECT_EQ(c.probe_stats.nonlinear_ops, 4u) << "one MTF per axial segment (4) into mode 1, nothing else";
}

TEST(ProbeProgramXml, DelayedDepthOfCutEqualsTheOpProgram) {
  const auto c = compare_along_a_run("bit_bounce_rgd.xml", 2.0);
  expect_equal_to_rounding(c, "bit_bounce_rgd");
}

TEST(ProbeProgramXml, SamplingLeavesTheStickSlipRunAsItIs) {
  // The same run with and without output samples at every output time: the same steps, RHS
  // evaluations and final state, bit for bit (a sample writes only slots the RHS recomputes).
  auto run = [](bool sample) {
    auto built = load_file(std::string(DRILLBOND_SOURCE_DIR) + "/models/stick_slip.xml");
    IntegratorSettings s;
    s.method = built.simulation.integrator;
    s.accuracy = built.simulation.accuracy;
    s.t_end = 20.0;
    s.dt_out = built.simulation.dt_out;
    std::vector<double> y(built.model->probe_count()), last;
    const auto outcome = integrate(*built.model, s, [&](double t, const double* x) {
      if (sample) built.model->sample_outputs(t, x, y.data());
      last.assign(x, x + built.model->state_size());
      return true;
    });
    EXPECT_EQ(outcome.reason, StopReason::Completed) << outcome.message;
    return std::make_pair(outcome.stats, last);
  };
  const auto [with, x_with] = run(true);
  const auto [without, x_without] = run(false);
  EXPECT_EQ(with.steps, without.steps);
  EXPECT_EQ(with.rhs_evaluations, without.rhs_evaluations);
  EXPECT_EQ(with.sliding.size(), without.sliding.size());
  ASSERT_EQ(x_with.size(), x_without.size());
  for (std::size_t i = 0; i < x_with.size(); ++i) EXPECT_EQ(x_with[i], x_without[i]) << "state " << i;
}

}  // namespace
}  // namespace drillbond::xml
