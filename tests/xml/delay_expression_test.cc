// delay(S, tau) in user expressions (graph/law.h): an XML model of x' = -x(t - 1) against the method
// of steps, and the errors for a delay that is negative, not a constant, or of something that is
// not a state.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/integrator.h"
#include "tests/support/error_of.h"
#include "xml/model_file.h"

namespace drillbond::xml {
namespace {

std::string decay_model(const std::string& tau_value, const std::string& source) {
  return "<model name=\"delayed_decay\">\n  <parameter name=\"tau\" value=\"" + tau_value +
         "\"/>\n  <element id=\"S\" type=\"Sf\" value=\"" + source +
         "\"/>\n"
         "  <element id=\"C1\" type=\"C\" compliance=\"1\" q0=\"1\"/>\n"
         "  <element id=\"j\" type=\"1\"/>\n"
         "  <bond from=\"S\" to=\"j\"/> <bond from=\"j\" to=\"C1\"/>\n"
         "  <probe name=\"x\" element=\"C1\" quantity=\"state\"/>\n"
         "</model>";
}

std::string delay_error_of(const std::string& text) {
  return test_support::error_of([&] { build(parse_string(text, "m.xml"), {}); });
}

// The method of steps for x' = -x(t - 1) with x = 1 for t <= 0 (Bellman & Cooke 1963; Driver 1977):
// x(t) = sum_{k=0}^{floor(t)+1} (-1)^k (t - k + 1)^k / k!, a polynomial of degree m + 1 on [m, m + 1].
double method_of_steps(double t) {
  double sum = 0, factorial = 1;
  for (int k = 0; k <= static_cast<int>(std::floor(t)) + 1; ++k) {
    if (k > 0) factorial *= k;
    sum += (k % 2 ? -1.0 : 1.0) * std::pow(t - k + 1, k) / factorial;
  }
  return sum;
}

TEST(DelayExpression, UnitDelayDecayMatchesTheMethodOfSteps) {
  auto built = load_string(decay_model("2/2", "-delay(C1.state, tau)"));
  EXPECT_DOUBLE_EQ(built.model->max_step_limit(), 1.0);  // a step never reads beyond the recorded past
  for (const std::string method : {"dopri5", "rk-merson", "cvode-bdf"}) {
    IntegratorSettings s;
    s.method = method;
    s.t_end = 3.0;
    s.dt_out = 0.01;
    s.accuracy = 1e-10;
    double worst = 0;
    std::vector<double> y(1);
    const RunOutcome out = integrate(*built.model, s, [&](double t, const double* x) {
      built.model->sample_outputs(t, x, y.data());
      worst = std::max(worst, std::fabs(y[0] - method_of_steps(t)));
      return true;
    });
    ASSERT_EQ(out.reason, StopReason::Completed) << out.message;
    EXPECT_LT(worst, 1e-6) << method;
  }
}

TEST(DelayExpression, BadDelaysAreNamedWithFileAndLine) {
  const std::string negative = delay_error_of(decay_model("-1", "-delay(C1.state, tau)"));
  EXPECT_NE(negative.find("m.xml:3: error:"), std::string::npos) << negative;
  EXPECT_NE(negative.find("is negative"), std::string::npos) << negative;
  const std::string varying = delay_error_of(decay_model("1", "-delay(C1.state, 1 + t)"));
  EXPECT_NE(varying.find("m.xml:3: error:"), std::string::npos) << varying;
  EXPECT_NE(varying.find("must be a constant"), std::string::npos) << varying;
  const std::string of_state = delay_error_of(decay_model("1", "-delay(C1.state, C1.state)"));
  EXPECT_NE(of_state.find("must be a constant"), std::string::npos) << of_state;
  const std::string parameter = delay_error_of(decay_model("1", "-delay(tau, 1)"));
  EXPECT_NE(parameter.find("m.xml:3: error:"), std::string::npos) << parameter;
  EXPECT_NE(parameter.find("'tau' is not a state"), std::string::npos) << parameter;
  const std::string unknown = delay_error_of(decay_model("1", "-delay(C2.state, 1)"));
  EXPECT_NE(unknown.find("m.xml:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("delay() of 'C2.state'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("not a state"), std::string::npos) << unknown;
  const std::string malformed = delay_error_of(decay_model("1", "-delay(C1.state)"));
  EXPECT_NE(malformed.find("write delay(state, tau)"), std::string::npos) << malformed;
}

}  // namespace
}  // namespace drillbond::xml
