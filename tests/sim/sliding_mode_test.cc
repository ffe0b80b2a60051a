// Sliding-mode integration (sim/sliding_mode.h) on switching surfaces, against closed forms:
// the state reaches the surface, slides on it without chattering (few steps), and leaves it when the
// Filippov condition fails. Every integrator backend.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "compiler/compiled_model.h"
#include "sim/integrator.h"
#include "sim/sliding_mode.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

// C = R = 1 on a 1-junction with Se = (x >= 1 ? A : 2): x' = Se - x. From x(0) = 0, x = 2 (1 - e^-t)
// reaches 1 at t = ln 2; there x' = A - 1 < 0 above and +1 below: Filippov sliding, x = 1 for ever.
std::string switched_rc(const std::string& above) {
  return R"(<model name="switched_rc">
  <element id="S" type="Se" value="C1.state >= 1 ? )" +
         above + R"( : 2"/>
  <element id="C1" type="C" compliance="1"/>
  <element id="R1" type="R" resistance="1"/>
  <element id="j" type="1"/>
  <bond from="S" to="j"/> <bond from="j" to="C1"/> <bond from="j" to="R1"/>
  <probe name="x" element="C1" quantity="state"/>
</model>)";
}

struct Run {
  RunOutcome outcome;
  std::vector<double> t, x;
};

Run run(const std::string& model, const std::string& method, double t_end) {
  auto built = xml::load_string(model);
  IntegratorSettings s;
  s.method = method;
  s.t_end = t_end;
  s.dt_out = 0.01;
  s.accuracy = 1e-7;
  Run r;
  std::vector<double> y(built.model->probe_count());
  r.outcome = integrate(*built.model, s, [&](double t, const double* x) {
    built.model->sample_outputs(t, x, y.data());
    r.t.push_back(t);
    r.x.push_back(y[0]);
    return true;
  });
  return r;
}

class SlidingModeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SlidingModeTest, PeerCaseSlidesOnTheSurfaceInFewSteps) {
  const auto r = run(switched_rc("-1.5"), GetParam(), 10.0);
  ASSERT_EQ(r.outcome.reason, StopReason::Completed) << r.outcome.message;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double exact = r.t[i] < std::log(2.0) ? 2 * (1 - std::exp(-r.t[i])) : 1.0;
    ASSERT_NEAR(r.x[i], exact, 1e-5) << "t = " << r.t[i];
  }
  // Chattering below x = 1 took 460854 dopri5 steps for 10 s; sliding takes a few thousand at most.
  EXPECT_LT(r.outcome.stats.steps, 5000) << GetParam();
  // The report: sliding from the first output on the surface (t = ln 2 = 0.693) to the end, named by
  // the element and the relation as written (an output that lands just off the layer may split it).
  const auto& sl = r.outcome.stats.sliding;
  ASSERT_GE(sl.size(), 1u);
  EXPECT_NEAR(sl.front().t_begin, std::log(2.0), 0.011);
  EXPECT_DOUBLE_EQ(sl.back().t_end, 10.0);
  double covered = 0;
  for (const auto& s : sl) covered += s.t_end - s.t_begin;
  EXPECT_GT(covered, 0.98 * (10.0 - std::log(2.0)));
  EXPECT_EQ(sl.front().surface, "S: C1.state >= 1");
}

TEST_P(SlidingModeTest, LeavesTheSurfaceWhenTheFieldAbovePointsAway) {
  // Above the surface Se = -1.5 + t/2: the field there, t/2 - 2.5, turns outward at t = 5, after which
  // x' = t/2 - 1.5 - x with x(5) = 1: x = t/2 - 2 + e^(5 - t)/2.
  const auto r = run(switched_rc("-1.5 + t/2"), GetParam(), 8.0);
  ASSERT_EQ(r.outcome.reason, StopReason::Completed) << r.outcome.message;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double exact = t < std::log(2.0) ? 2 * (1 - std::exp(-t)) : (t < 5 ? 1.0 : t / 2 - 2 + std::exp(5 - t) / 2);
    ASSERT_NEAR(r.x[i], exact, 1e-5) << "t = " << t;
  }
  ASSERT_GE(r.outcome.stats.sliding.size(), 1u);
  EXPECT_NEAR(r.outcome.stats.sliding.back().t_end, 5.0, 0.011);
}

TEST_P(SlidingModeTest, CoulombFrictionSticks) {
  // Mass 1 with velocity v0 = 1 under a force 0.5 and Coulomb friction -sign(v): v = 1 - t/2 until
  // t = 2, then it sticks (|0.5| < 1: both sides point at v = 0), travelling 1 in all.
  const std::string model = R"M(<model name="stiction">
  <element id="F" type="Se" value="0.5"/>
  <element id="Ff" type="Se" value="-sign(m.state)"/>
  <element id="m" type="I" inertance="1" p0="1"/>
  <element id="pos" type="C" compliance="1e300"/>
  <element id="j" type="1"/>
  <bond from="F" to="j"/> <bond from="Ff" to="j"/> <bond from="j" to="m"/> <bond from="j" to="pos"/>
  <probe name="v" element="m" quantity="flow"/>
  <probe name="x" element="pos" quantity="state"/>
</model>)M";
  auto built = xml::load_string(model);
  IntegratorSettings s;
  s.method = GetParam();
  s.t_end = 6.0;
  s.dt_out = 0.5;
  s.accuracy = 1e-7;
  std::vector<double> y(2);
  RunOutcome out = integrate(*built.model, s, [&](double t, const double* x) {
    built.model->sample_outputs(t, x, y.data());
    EXPECT_NEAR(y[0], t < 2 ? 1 - t / 2 : 0.0, 1e-5) << "t = " << t;
    EXPECT_NEAR(y[1], t < 2 ? t - t * t / 4 : 1.0, 1e-5) << "t = " << t;
    return true;
  });
  ASSERT_EQ(out.reason, StopReason::Completed) << out.message;
  EXPECT_LT(out.stats.steps, 5000);
  ASSERT_GE(out.stats.sliding.size(), 1u);
  EXPECT_DOUBLE_EQ(out.stats.sliding.front().t_begin, 2.0);
}

TEST(SlidingModeRuns, ForcedSideBelongsToOneRun) {
  // Two runs of one program: forcing the switch in one run changes its field only. x(0) = 0, so the
  // field as written is Se - x = 2; forced above the surface it is -1.5.
  auto built = xml::load_string(switched_rc("-1.5"));
  CompiledModel other(built.model->program());
  ASSERT_EQ(built.model->event_count(), 1u);
  ASSERT_TRUE(built.model->event_forceable(0));
  std::vector<double> x(built.model->state_size(), 0.0), f(x.size()), g(x.size());
  built.model->initial_state(x.data());
  built.model->force_event_side(0, +1);
  built.model->derivatives(0.0, x.data(), f.data());
  other.derivatives(0.0, x.data(), g.data());
  EXPECT_DOUBLE_EQ(f[0], -1.5);
  EXPECT_DOUBLE_EQ(g[0], 2.0);
  built.model->force_event_side(0, 0);
  built.model->derivatives(0.0, x.data(), f.data());
  EXPECT_DOUBLE_EQ(f[0], 2.0);
  EXPECT_EQ(other.event_name(0), "S: C1.state >= 1");
}

TEST_P(SlidingModeTest, CoupledRelaySlidesOnTheIntersectionOfTwoSurfaces) {
  // x' = -sign(x) - sign(y)/2, y' = -sign(y) + sign(x)/2 from (1, 1/2): both fall until x = 0 at
  // t = 2/3 (y = 1/6); then x slides on x = 0 with the equivalent control sign(x) -> -1/2, so
  // y' = -5/4 and y reaches 0 at t = 4/5; from there the four fields around the origin all point
  // into it and the state rests at (0, 0) (the intersection of both surfaces).
  const std::string model = R"M(<model name="relay2">
  <element id="S1" type="Sf" value="-sign(C1.state) - 0.5*sign(C2.state)"/>
  <element id="S2" type="Sf" value="-sign(C2.state) + 0.5*sign(C1.state)"/>
  <element id="C1" type="C" compliance="1" q0="1"/>
  <element id="C2" type="C" compliance="1" q0="0.5"/>
  <element id="j1" type="1"/> <element id="j2" type="1"/>
  <bond from="S1" to="j1"/> <bond from="j1" to="C1"/> <bond from="S2" to="j2"/> <bond from="j2" to="C2"/>
  <probe name="x" element="C1" quantity="state"/> <probe name="y" element="C2" quantity="state"/>
</model>)M";
  auto built = xml::load_string(model);
  IntegratorSettings s;
  s.method = GetParam();
  s.t_end = 10.0;
  s.dt_out = 0.01;
  s.accuracy = 1e-7;
  std::vector<double> y(2);
  double worst = 0;
  RunOutcome out = integrate(*built.model, s, [&](double t, const double* x) {
    built.model->sample_outputs(t, x, y.data());
    const double ex = t < 2.0 / 3 ? 1 - 1.5 * t : 0.0;
    const double ey = t < 2.0 / 3 ? 0.5 - 0.5 * t : (t < 0.8 ? 1.0 / 6 - 1.25 * (t - 2.0 / 3) : 0.0);
    worst = std::max({worst, std::fabs(y[0] - ex), std::fabs(y[1] - ey)});
    return true;
  });
  ASSERT_EQ(out.reason, StopReason::Completed) << out.message;
  EXPECT_LT(worst, 1e-5);
  // Treating one surface at a time (the other as written, flipping with its sign) chattered here. The
  // report names each surface by its first switch in the compiled order (S2 before S1 here).
  EXPECT_LT(out.stats.steps, 500) << GetParam();
  ASSERT_GE(out.stats.sliding.size(), 2u);
  EXPECT_EQ(out.stats.sliding.front().surface, "S2: sign(C1.state)");
  EXPECT_NEAR(out.stats.sliding.front().t_begin, 2.0 / 3, 0.011);
  EXPECT_EQ(out.stats.sliding.back().surface, "S2: sign(C2.state) and S2: sign(C1.state)");
  EXPECT_NEAR(out.stats.sliding.back().t_begin, 0.8, 0.011);
  EXPECT_DOUBLE_EQ(out.stats.sliding.back().t_end, 10.0);
}

TEST_P(SlidingModeTest, TwoCoulombMassesOnASpringStickTogether) {
  // Masses 1 and 1 at v = 1 on a relaxed spring k = 1; a force 1/2 and friction sign(v1) on the
  // first, friction sign(v2)/2 on the second: both decelerate at 1/2, the spring stays relaxed, and
  // at t = 2 both stop 1 from the start and stick (net force 1/2 < 1 and 0 < 1/2): the state reaches
  // and stays on the intersection of the two stick surfaces v1 = 0 and v2 = 0.
  const std::string model = R"M(<model name="two_stiction">
  <element id="F" type="Se" value="0.5"/>
  <element id="Ff1" type="Se" value="-sign(m1.state)"/>
  <element id="Ff2" type="Se" value="-0.5*sign(m2.state)"/>
  <element id="m1" type="I" inertance="1" p0="1"/> <element id="m2" type="I" inertance="1" p0="1"/>
  <element id="x1" type="C" compliance="1e300"/> <element id="x2" type="C" compliance="1e300"/>
  <element id="k" type="C" compliance="1"/>
  <element id="j1" type="1"/> <element id="j2" type="1"/> <element id="s" type="0"/>
  <bond from="F" to="j1"/> <bond from="Ff1" to="j1"/> <bond from="j1" to="m1"/> <bond from="j1" to="x1"/>
  <bond from="Ff2" to="j2"/> <bond from="j2" to="m2"/> <bond from="j2" to="x2"/>
  <bond from="j1" to="s"/> <bond from="s" to="j2"/> <bond from="s" to="k"/>
  <probe name="v1" element="m1" quantity="flow"/> <probe name="v2" element="m2" quantity="flow"/>
  <probe name="x1" element="x1" quantity="state"/> <probe name="x2" element="x2" quantity="state"/>
</model>)M";
  auto built = xml::load_string(model);
  IntegratorSettings s;
  s.method = GetParam();
  s.t_end = 20.0;
  s.dt_out = 0.5;
  s.accuracy = 1e-7;
  std::vector<double> y(4);
  RunOutcome out = integrate(*built.model, s, [&](double t, const double* x) {
    built.model->sample_outputs(t, x, y.data());
    const double v = t < 2 ? 1 - t / 2 : 0.0, pos = t < 2 ? t - t * t / 4 : 1.0;
    EXPECT_NEAR(y[0], v, 1e-5) << "t = " << t;
    EXPECT_NEAR(y[1], v, 1e-5) << "t = " << t;
    EXPECT_NEAR(y[2], pos, 1e-5) << "t = " << t;
    EXPECT_NEAR(y[3], pos, 1e-5) << "t = " << t;
    return true;
  });
  ASSERT_EQ(out.reason, StopReason::Completed) << out.message;
  EXPECT_LT(out.stats.steps, 500) << GetParam();
  ASSERT_GE(out.stats.sliding.size(), 1u);
  EXPECT_EQ(out.stats.sliding.back().surface, "Ff2: sign(m2.state) and Ff1: sign(m1.state)");
  EXPECT_DOUBLE_EQ(out.stats.sliding.back().t_begin, 2.0);
}

TEST(IntersectionWeights, AffineFieldGivesTheEquivalentControl) {
  // g1' = -s1 - s2/2 + 0.2, g2' = -s2 + s1/2 - 0.1 with s = 2a - 1 at the corners: affine in (s1, s2),
  // so the bilinear weights are Utkin's equivalent control, the solution of the 2x2 linear system
  // -s1 - s2/2 = -0.2, s1/2 - s2 = 0.1: s1 = 0.2, s2 = 0.
  double r1[4], r2[4];
  const int sides[4][2] = {{-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
  for (int c = 0; c < 4; ++c) {
    r1[c] = -sides[c][0] - 0.5 * sides[c][1] + 0.2;
    r2[c] = -sides[c][1] + 0.5 * sides[c][0] - 0.1;
  }
  double a1 = 0, a2 = 0;
  ASSERT_TRUE(sim_detail::intersection_weights(r1, r2, 0.0, 0.0, a1, a2));
  EXPECT_NEAR(2 * a1 - 1, 0.2, 1e-12);
  EXPECT_NEAR(2 * a2 - 1, 0.0, 1e-12);
  // A field that crosses g2 = 0 (g2' < 0 on both sides) does not slide on the intersection.
  for (int c = 0; c < 4; ++c) r2[c] = -2.0 + 0.5 * sides[c][0];
  EXPECT_FALSE(sim_detail::intersection_weights(r1, r2, 0.0, 0.0, a1, a2));
}

INSTANTIATE_TEST_SUITE_P(Backends, SlidingModeTest, ::testing::Values("dopri5", "cvode-bdf"));

}  // namespace
}  // namespace drillbond
