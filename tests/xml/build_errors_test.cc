// Every error of a model file at once: the parser and the builder go on past an error and report
// them together, each with its file and line; the integrator name is checked with the settings,
// before the graph is built and compiled.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "xml/model_file.h"

namespace drillbond::xml {
namespace {

// The errors a model's parse and build report, as (line, message) pairs.
std::vector<std::pair<int, std::string>> errors_of(const std::string& text, const BuildOptions& options = {}) {
  try {
    build(parse_string(text, "m.xml"), options);
  } catch (const ModelErrors& e) {
    std::vector<std::pair<int, std::string>> out;
    for (const auto& one : e.errors()) out.emplace_back(one.where().line, one.detail());
    return out;
  } catch (const ModelError& e) {
    return {{e.where().line, e.detail()}};
  }
  return {};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(BuildErrors, ThreeSchemaErrorsAreReportedTogetherWithTheirLines) {
  const std::string model = R"(<model name="m">
  <parameter name="K" value="100"/>
  <element id="k" type="C" stifness="K"/>
  <parameter name="K" value="200"/>
  <plot name="p" y="x" style="dots"/>
</model>)";
  const auto errors = errors_of(model);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].first, 3);
  EXPECT_TRUE(contains(errors[0].second, "unknown attribute 'stifness'")) << errors[0].second;
  EXPECT_EQ(errors[1].first, 4);
  EXPECT_TRUE(contains(errors[1].second, "parameter 'K' defined twice")) << errors[1].second;
  EXPECT_EQ(errors[2].first, 5);
  EXPECT_TRUE(contains(errors[2].second, "style must be line, points or linepoints")) << errors[2].second;
}

TEST(BuildErrors, ThreeBuildErrorsAreReportedTogetherAndWhatListsThemOnePerLine) {
  const std::string model = R"(<model name="m">
  <element id="m" type="I" inertance="1"/>
  <element id="r" type="R" resistance="-2"/>
  <element id="j" type="1"/>
  <bond from="j" to="m"/>
  <bond from="j" to="r"/>
  <bond from="j" to="spring"/>
  <probe name="x" component="nothing" output="w"/>
</model>)";
  const auto errors = errors_of(model);
  ASSERT_EQ(errors.size(), 3u) << "the bond to the failed R is not reported again";
  EXPECT_EQ(errors[0].first, 3);
  EXPECT_TRUE(contains(errors[0].second, "negative resistance")) << errors[0].second;
  EXPECT_EQ(errors[1].first, 7);
  EXPECT_TRUE(contains(errors[1].second, "bond end 'spring'")) << errors[1].second;
  EXPECT_EQ(errors[2].first, 8);
  EXPECT_TRUE(contains(errors[2].second, "unknown component 'nothing'")) << errors[2].second;
  try {
    build(parse_string(model, "m.xml"));
    FAIL() << "the model has errors";
  } catch (const ModelError& e) {  // the CLI catches ModelError and prints what()
    EXPECT_EQ(std::string(e.what()),
              "m.xml:3: error: element 'r': a negative resistance generates energy; resistance must be >= 0\n"
              "m.xml:7: error: bond end 'spring' is not an element of this model\n"
              "m.xml:8: error: probe 'x': unknown component 'nothing'");
  }
}

TEST(BuildErrors, OneErrorIsThrownAsItself) {
  const std::string model = "<model name='m'>\n<element id='c' type='C' stiffness='0'/></model>";
  try {
    build(parse_string(model, "m.xml"));
    FAIL() << "stiffness 0 is refused";
  } catch (const ModelErrors&) {
    FAIL() << "a single error is not wrapped";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), "m.xml:2: error: element 'c': stiffness 0 is no spring; remove the C");
  }
}

// A Bha and an AxialRod with a bad parameter each, a RadialContact and a HoistingSpring connected to
// them, and an independent bad element. With NM, L and CK at good values the same file builds.
const char* kFailedComponentsWithPeers = R"(<model name="m">
  <parameter name="NM" value="-3"/>
  <parameter name="L" value="-1"/>
  <parameter name="CK" value="-1"/>
  <component id="bha" type="Bha" wob="100e3" modes="NM" planes="2" element_length="0.5">
    <bit diameter="12-1/4 in" condition="pinned"/>
    <section name="collar" length="10" outer_diameter="8 in" inner_diameter="0.0714"/>
    <top condition="pinned"/>
    <point name="s1" x="5"/>
  </component>
  <component id="wall" type="RadialContact" clearance="0.05" stiffness="5e9" collar_radius="0.1016"/>
  <connect from="bha.s1.x" to="wall.x"/>
  <connect from="bha.s1.y" to="wall.y"/>
  <component id="rod" type="AxialRod" length="L" outer_diameter="0.127" inner_diameter="0.1086"/>
  <component id="hook" type="HoistingSpring" stiffness="1e6"/>
  <connect from="hook.port" to="rod.top"/>
  <element id="k" type="C" compliance="CK"/>
  <element id="m" type="I" inertance="1"/>
  <element id="j" type="1"/>
  <bond from="j" to="k"/>
  <bond from="j" to="m"/>
</model>)";

TEST(BuildErrors, AFailedComponentIsReportedOnceNotAgainAsUnconnectedPortsOfItsPeers) {
  const auto errors = errors_of(kFailedComponentsWithPeers);
  ASSERT_EQ(errors.size(), 3u) << "wall and hook do not report their ports unconnected";
  EXPECT_EQ(errors[0].first, 5);
  EXPECT_TRUE(contains(errors[0].second, "component 'bha' (Bha): parameter 'modes' = -3 must be >= 1"))
      << errors[0].second;
  EXPECT_EQ(errors[1].first, 14);
  EXPECT_TRUE(contains(errors[1].second, "component 'rod' (AxialRod): parameter 'length'")) << errors[1].second;
  EXPECT_EQ(errors[2].first, 17);
  EXPECT_TRUE(contains(errors[2].second, "element 'k': compliance must be > 0")) << errors[2].second;
  for (const auto& [line, message] : errors) EXPECT_FALSE(contains(message, "not connected")) << message;
  // The suppressed errors were consequences only: with good values nothing is left to report.
  BuildOptions good;
  good.overrides = {{"NM", 4}, {"L", 100}, {"CK", 1e-3}};
  EXPECT_EQ(errors_of(kFailedComponentsWithPeers, good).size(), 0u);
}

TEST(BuildErrors, AConnectionWithOneBadEndIsReportedOnceNotAgainByTheComponentAtTheOtherEnd) {
  const std::string model = R"(<model name="m">
  <component id="hook" type="HoistingSpring" stiffness="1e6"/>
  <connect from="hook.port" to="rood.top"/>
  <component id="wall" type="RadialContact" clearance="0.05" stiffness="5e9"/>
</model>)";
  const auto errors = errors_of(model);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].first, 3);
  EXPECT_TRUE(contains(errors[0].second, "connect to 'rood.top': no component port or element of that name"))
      << errors[0].second;
  // The contact connected nowhere is an error of its own, still reported.
  EXPECT_EQ(errors[1].first, 4);
  EXPECT_TRUE(contains(errors[1].second, "component 'wall': port 'x' is not connected")) << errors[1].second;
}

// A top drive's rotation and a hoisting spring's axial motion on plain junctions: on one, on two joined
// through a 0-junction, or on two joined through a TF (a conversion, as a pinion on a rack).
std::string top_drive_and_hook(const std::string& link) {
  return R"(<model name="m">
  <component id="td" type="TopDrive" inertia="500" kp="3000" rpm="60"/>
  <component id="hook" type="HoistingSpring" stiffness="1e6"/>
  <element id="j1" type="1"/>
  <element id="j2" type="1"/>
  )" + link +
         R"(
  <bond from="j1" to="link"/>
  <bond from="link" to="j2"/>
  <connect from="td.string" to="j1"/>
  <connect from="j2" to="hook.port"/>
</model>)";
}

TEST(BuildErrors, ARotationalPortAndAnAxialPortOnOnePlainJunctionAreRefusedNamingBothEnds) {
  const std::string model = R"(<model name="m">
  <component id="td" type="TopDrive" inertia="500" kp="3000" rpm="60"/>
  <component id="hook" type="HoistingSpring" stiffness="1e6"/>
  <element id="j1" type="1"/>
  <connect from="td.string" to="j1"/>
  <connect from="j1" to="hook.port"/>
</model>)";
  const auto errors = errors_of(model);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].first, 6);
  EXPECT_EQ(errors[0].second,
            "connect 'hook.port' (axial) to 'j1': element 'j1' already carries the rotational motion of 'td.string' "
            "(connected at m.xml:5); one junction carries one motion: put a TF or GY between them to convert");
}

TEST(BuildErrors, ARotationalPortAndAnAxialPortOnJunctionsJoinedByABondAreRefused) {
  const auto errors = errors_of(top_drive_and_hook(R"(<element id="link" type="0"/>)"));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].first, 10);
  EXPECT_TRUE(contains(errors[0].second,
                       "connect 'hook.port' (axial) to 'j2': elements 'j1' and 'j2' (joined by "
                       "bonds through junctions) already carry the rotational motion of 'td.string'"))
      << errors[0].second;
}

TEST(BuildErrors, ARotationalPortAndAnAxialPortJoinedThroughATransformerBuild) {
  EXPECT_TRUE(errors_of(top_drive_and_hook(R"(<element id="link" type="TF" ratio="0.1"/>)")).empty());
}

// Two efforts imposed on one 0-junction: a causal conflict that only compile finds.
const char* kConflictingSources = R"(<model name="m">
  <element id="e1" type="Se" value="1"/>
  <element id="e2" type="Se" value="2"/>
  <element id="z" type="0"/>
  <bond from="e1" to="z"/>
  <bond from="e2" to="z"/>
  <simulation integrator="euler-magic"/>
</model>)";

TEST(BuildErrors, UnknownIntegratorInTheFileIsFoundBeforeCompileAtItsLine) {
  BuildOptions o;
  o.integrators = {"dopri5", "rk-merson"};
  const auto errors = errors_of(kConflictingSources, o);
  ASSERT_EQ(errors.size(), 1u) << "compile (the causal conflict) is not reached";
  EXPECT_EQ(errors[0].first, 7);
  EXPECT_TRUE(contains(errors[0].second, "simulation integrator: unknown integrator 'euler-magic'"))
      << errors[0].second;
  EXPECT_TRUE(contains(errors[0].second, "valid names: dopri5, rk-merson")) << errors[0].second;
}

TEST(BuildErrors, UnknownIntegratorFromTheCommandLineIsACommandLineError) {
  BuildOptions o;
  o.integrators = {"dopri5", "rk-merson"};
  o.simulation.integrator = "rk-mersen";
  try {
    build(parse_string(kConflictingSources, "m.xml"), o);
    FAIL() << "the integrator name is refused";
  } catch (const CommandLineSettingError& e) {
    EXPECT_TRUE(contains(e.what(), "--integrator: unknown integrator 'rk-mersen'")) << e.what();
  }
  // The same check without building: what `simulate` runs before it creates the output folder.
  EXPECT_THROW(simulation_settings(parse_string(kConflictingSources, "m.xml"), {}, o.simulation, o.integrators),
               CommandLineSettingError);
}

TEST(BuildErrors, PlotReferencesAreResolvedByTheBuild) {
  const std::string model = R"(<model name="m">
  <element id="k" type="C" stiffness="2"/>
  <element id="m" type="I" inertance="1"/>
  <element id="j" type="1"/>
  <bond from="j" to="k"/>
  <bond from="j" to="m"/>
  <probe name="x" element="k"/>
  <plot name="p" x="time" y="x,v"/>
  <plot name="q" y="x" hline="X_max"/>
</model>)";
  const auto errors = errors_of(model);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].first, 8);
  EXPECT_EQ(errors[0].second, "plot 'p': no probe named 'v'");
  EXPECT_EQ(errors[1].first, 9);
  EXPECT_TRUE(contains(errors[1].second, "plot 'q': reference line 'X_max'")) << errors[1].second;
}

}  // namespace
}  // namespace drillbond::xml
