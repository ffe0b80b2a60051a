// drillbond upgrade: legacy MultiSpanBha elements rewritten as Bha tool lists. References independent of
// the upgrade: the old model itself (the same BHA must give the same modes, states and probes), and the
// closed forms of the beams the upgraded lists describe (pinned-pinned beam-column, two equal spans over
// a middle pin, clamped-pinned and clamped-free beams).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "app/model_upgrade.h"
#include "components/bha.h"
#include "components/multi_span_bha.h"
#include "xml/model_file.h"

namespace {

using namespace drillbond;
namespace fs = std::filesystem;
constexpr double kUpgradePi = std::numbers::pi;
const std::string kStudyFixture = DRILLBOND_SOURCE_DIR "/tests/app/data/vibration_assisted_drilling_multispan.xml";

std::string upgrade_read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path upgrade_temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("drillbond_upgrade_" + name + "_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

// Runs `drillbond upgrade ARGS`, stdout and stderr into `log`; the exit status.
int upgrade_cli(const std::string& args, const fs::path& log) {
  const std::string cmd = "'" DRILLBOND_BINARY_DIR "/app/drillbond' upgrade " + args + " >'" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const components::Component& upgrade_component(const xml::BuiltModel& b, const std::string& id) {
  for (const auto& c : b.components)
    if (c->id() == id) return *c;
  throw std::runtime_error("no component " + id);
}

// The text outside the first <component id="bha" ...> ... </component>.
std::pair<std::string, std::string> outside_bha(const std::string& text) {
  const auto a = text.find("<component id=\"bha\""), b = text.find("</component>", a);
  EXPECT_NE(a, std::string::npos);
  EXPECT_NE(b, std::string::npos);
  return {text.substr(0, a), text.substr(b + std::string("</component>").size())};
}

// A one-component model around a MultiSpanBha given by its attributes and points.
std::string upgrade_model_text(const std::string& bha) {
  return "<model name=\"upgrade\">\n  <!-- kept as it is -->\n  " + bha +
         "\n  <simulation t_end=\"0.01\"/>\n</model>\n";
}

// 8 in x 2-13/16 in steel collar, in air: EI and mass per length written here.
struct UpgradeCollar {
  double E = 210e9, rho = 7850, Do = 0.2032, Di = 0.0714;
  double EI() const { return E * kUpgradePi * (std::pow(Do, 4) - std::pow(Di, 4)) / 64; }
  double mu() const { return rho * kUpgradePi * (Do * Do - Di * Di) / 4; }
  // Pinned-pinned span a under constant compression P: f_n = (n pi / a)^2 sqrt(EI / mu) / 2 pi
  // x sqrt(1 - P a^2 / (n^2 pi^2 EI)) (Timoshenko & Young, Vibration Problems in Engineering, 5.12).
  double pinned_pinned(double a, int n, double P) const {
    const double k = n * kUpgradePi / a;
    return k * k * std::sqrt(EI() / mu()) / (2 * kUpgradePi) * std::sqrt(1 - P / (k * k * EI()));
  }
};

TEST(UpgradeCommand, StudyModelKeepsItsModesStatesAndProbesAndTheRestOfTheFile) {
  const fs::path dir = upgrade_temp_dir("study");
  const fs::path out = dir / "upgraded.xml";
  ASSERT_EQ(upgrade_cli("'" + kStudyFixture + "' -o '" + out.string() + "'", dir / "log.txt"), 0)
      << upgrade_read(dir / "log.txt");
  const std::string before = upgrade_read(kStudyFixture), after = upgrade_read(out);
  EXPECT_EQ(after.find("MultiSpanBha\""), std::string::npos);
  EXPECT_EQ(outside_bha(before), outside_bha(after));  // comments, layout and every other element as they were

  const auto old_model = xml::load_file(kStudyFixture);
  const auto new_model = xml::load_file(out.string());
  const auto& old = dynamic_cast<const components::MultiSpanBha&>(upgrade_component(old_model, "bha"));
  const auto& bha = dynamic_cast<const components::Bha&>(upgrade_component(new_model, "bha"));
  ASSERT_EQ(bha.modes(), old.modes());
  // The meshes differ (20 elements per span against 0.4667 m elements): within the old mesh's own
  // discretisation error, 1.1e-4 at mode 5 against a 0.05 m mesh (measured 9.6e-5 between the two).
  for (std::size_t n = 1; n <= old.modes(); ++n)
    EXPECT_NEAR(bha.frequency(n), old.frequency(n), 1e-4 * old.frequency(n)) << "mode " << n;
  const auto& st = bha.layout().stabilizers;
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].name, "stabilizer1");  // `drillbond static` rows keep their names
  EXPECT_NEAR(st[0].position, 1.0, 1e-12);
  EXPECT_NEAR(st[1].position, 10.0, 1e-12);
  EXPECT_TRUE(st[0].pinned && st[1].pinned);
  EXPECT_NEAR(bha.layout().length(), 28.0, 1e-12);
  ASSERT_TRUE(bha.axial());
  EXPECT_EQ(bha.axial()->segments(), 6u);
  EXPECT_TRUE(bha.axial()->chain().end_prestress);
  EXPECT_EQ(new_model.model->physical_state_count(), old_model.model->physical_state_count());
  EXPECT_EQ(new_model.probe_names, old_model.probe_names);
}

// The study's BHA with three equal spans (stabilizers at L/3 and 2L/3, the contact points at the span
// middles): 12 elements per span and element_length L/36 are the same mesh, so what is left is the
// mapping (sections, stabilizers, ends, axial options, drag, points): every frequency, and every probe at
// the static start (the axial chain's segment forces, the contact points), agree to round-off.
TEST(UpgradeCommand, OnTheSameMeshTheUpgradedBhaIsTheOldOne) {
  std::string text = upgrade_read(kStudyFixture);
  const auto swap = [&text](const std::string& from, const std::string& to) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
  };
  swap("elements_per_span=\"20\"", "elements_per_span=\"12\"");
  swap("stabilizer1_position=\"1\"", "stabilizer1_position=\"L_bha/3\"");
  swap("stabilizer2_position=\"10\"", "stabilizer2_position=\"2*L_bha/3\"");
  swap("name=\"s1\" x=\"0.5\"", "name=\"s1\" x=\"L_bha/6\"");
  swap("name=\"s2\" x=\"5.5\"", "name=\"s2\" x=\"L_bha/2\"");
  swap("name=\"s3\" x=\"19\"", "name=\"s3\" x=\"5*L_bha/6\"");
  const auto up = app::upgrade_model(text, "equal_spans.xml");
  ASSERT_EQ(up.upgraded.size(), 1u);
  EXPECT_EQ(up.upgraded[0].elements_before, 36u);
  EXPECT_EQ(up.upgraded[0].elements_after, 36u);
  EXPECT_NE(up.text.find("length=\"L_bha - (2*L_bha/3)\""), std::string::npos) << up.text;
  auto old_model = xml::load_string(text), new_model = xml::load_string(up.text);
  const auto& old = dynamic_cast<const components::MultiSpanBha&>(upgrade_component(old_model, "bha"));
  const auto& bha = dynamic_cast<const components::Bha&>(upgrade_component(new_model, "bha"));
  for (std::size_t n = 1; n <= old.modes(); ++n)
    EXPECT_NEAR(bha.frequency(n), old.frequency(n), 1e-9 * old.frequency(n)) << "mode " << n;
  EXPECT_LT(up.upgraded[0].largest_difference, 1e-9);
  auto& a = *old_model.model;
  auto& b = *new_model.model;
  ASSERT_EQ(a.state_size(), b.state_size());
  std::vector<double> xa(a.state_size()), xb(b.state_size()), ya(a.probe_count()), yb(b.probe_count());
  a.initial_state(xa.data());
  b.initial_state(xb.data());
  a.sample_outputs(0.0, xa.data(), ya.data());
  b.sample_outputs(0.0, xb.data(), yb.data());
  for (std::size_t k = 0; k < ya.size(); ++k)
    EXPECT_NEAR(yb[k], ya[k], 1e-9 * std::max(1.0, std::fabs(ya[k]))) << old_model.probe_names[k];
}

TEST(UpgradeCommand, UniformSpansMatchTheClosedForms) {
  const UpgradeCollar c;
  const double L = 20, P = 0.4 * kUpgradePi * kUpgradePi * c.EI() / (L * L);  // 0.4 of the Euler load
  const std::string collar = "youngs_modulus=\"210e9\" density=\"7850\" include_weight=\"0\" planes=\"1\" modes=\"3\"";
  {
    // One section, pinned-pinned, under 0.4 P_e.
    const auto up = app::upgrade_model(
        upgrade_model_text("<component id=\"bha\" type=\"MultiSpanBha\" section1_length=\"20\" "
                           "section1_outer_diameter=\"0.2032\" section1_inner_diameter=\"0.0714\" wob=\"" +
                           std::to_string(P) + "\" elements_per_span=\"40\" " + collar + "/>"),
        "pinned.xml");
    const auto m = xml::load_string(up.text);
    const auto& bha = dynamic_cast<const components::Bha&>(upgrade_component(m, "bha"));
    for (int n = 1; n <= 3; ++n)
      EXPECT_NEAR(bha.frequency(n), c.pinned_pinned(L, n, P), 1e-5 * c.pinned_pinned(L, n, P)) << "mode " << n;
  }
  {
    // Two sections of the same collar (5 m and 15 m) and a stabilizer at 10 m, inside section 2: the list
    // splits it (5, 5, 10 m); the lowest mode of two equal spans over a middle pin is one span's.
    const auto up = app::upgrade_model(
        upgrade_model_text("<component id=\"bha\" type=\"MultiSpanBha\" section1_length=\"5\" "
                           "section1_outer_diameter=\"0.2032\" section1_inner_diameter=\"0.0714\" "
                           "section2_length=\"L2\" section2_outer_diameter=\"0.2032\" "
                           "section2_inner_diameter=\"0.0714\" stabilizer1_position=\"S\" wob=\"" +
                           std::to_string(P) + "\" elements_per_span=\"40\" " + collar + "/>")
            .insert(std::string("<model name=\"upgrade\">\n").size(),
                    "  <parameter name=\"L2\" value=\"15\"/>\n  <parameter name=\"S\" value=\"10\"/>\n"),
        "two_spans.xml");
    EXPECT_NE(up.text.find("length=\"S - 5\""), std::string::npos) << up.text;
    EXPECT_NE(up.text.find("length=\"L2 + 5 - S\""), std::string::npos) << up.text;
    const auto m = xml::load_string(up.text);
    const auto& bha = dynamic_cast<const components::Bha&>(upgrade_component(m, "bha"));
    ASSERT_EQ(bha.layout().sections.size(), 3u);
    EXPECT_NEAR(bha.layout().sections[1].length, 5.0, 1e-12);
    EXPECT_NEAR(bha.layout().sections[2].length, 10.0, 1e-12);
    ASSERT_EQ(bha.layout().stabilizers.size(), 1u);
    EXPECT_NEAR(bha.layout().stabilizers[0].position, 10.0, 1e-12);
    EXPECT_NEAR(bha.frequency(1), c.pinned_pinned(L / 2, 1, P), 1e-5 * c.pinned_pinned(L / 2, 1, P));
  }
  // Clamped at the bit, pinned at the top: beta_1 L = 3.926602; clamped at the top, free bit:
  // beta_1 L = 1.875104 (roots of tan x = tanh x and cos x cosh x = -1; Blevins, Formulas for Natural
  // Frequency and Mode Shape, table 8-1). f = (beta L / L)^2 sqrt(EI / mu) / 2 pi, no axial load.
  for (const auto& [bit, top, betaL] : {std::tuple{"1", "0", 3.926602}, std::tuple{"2", "1", 1.875104}}) {
    const auto up = app::upgrade_model(
        upgrade_model_text("<component id=\"bha\" type=\"MultiSpanBha\" section1_length=\"20\" "
                           "section1_outer_diameter=\"0.2032\" section1_inner_diameter=\"0.0714\" bit_condition=\"" +
                           std::string(bit) + "\" top_condition=\"" + top + "\" elements_per_span=\"40\" " + collar +
                           "/>"),
        "ends.xml");
    const auto m = xml::load_string(up.text);
    const auto& bha = dynamic_cast<const components::Bha&>(upgrade_component(m, "bha"));
    const double f1 = std::pow(betaL / L, 2) * std::sqrt(c.EI() / c.mu()) / (2 * kUpgradePi);
    EXPECT_NEAR(bha.frequency(1), f1, 1e-5 * f1) << "bit " << bit << ", top " << top;
  }
}

TEST(UpgradeCommand, RefusesWhatItCannotMapAndKeepsTheTarget) {
  const fs::path dir = upgrade_temp_dir("refuse");
  const fs::path target = dir / "target.xml";
  std::ofstream(target) << "previous result\n";
  const auto refused = [&](const std::string& bha, const std::string& expected) {
    const fs::path model = dir / "model.xml";
    std::ofstream(model) << "<model name=\"upgrade\">\n  <parameter name=\"BC\" value=\"1\"/>\n  " << bha
                         << "\n</model>\n";
    EXPECT_EQ(upgrade_cli("'" + model.string() + "' -o '" + target.string() + "'", dir / "log.txt"), 1) << bha;
    const std::string log = upgrade_read(dir / "log.txt");
    EXPECT_NE(log.find(model.string() + ":" + expected), std::string::npos) << log;
    EXPECT_EQ(upgrade_read(target), "previous result\n");
  };
  // An end condition that follows a parameter: Bha's is a word.
  refused(
      "<component id=\"bha\" type=\"MultiSpanBha\" section1_length=\"20\" section1_outer_diameter=\"0.2\"\n"
      "             bit_condition=\"BC\"/>",
      "3: error: component 'bha': cannot upgrade to Bha: bit_condition = 'BC'");
  // A point that would share its name with a stabilizer of the list.
  refused(
      "<component id=\"bha\" type=\"MultiSpanBha\" section1_length=\"20\" section1_outer_diameter=\"0.2\"\n"
      "             stabilizer1_position=\"8\">\n    <point name=\"stabilizer1\" x=\"4\"/>\n  </component>",
      "5: error: component 'bha': cannot upgrade to Bha: point 'stabilizer1'");
}

TEST(UpgradeCommand, FileWithoutMultiSpanBhaIsWrittenUnchanged) {
  const fs::path dir = upgrade_temp_dir("none");
  const std::string model = DRILLBOND_SOURCE_DIR "/models/pendulum_bha.xml";
  ASSERT_EQ(upgrade_cli("'" + model + "' -o '" + (dir / "out.xml").string() + "'", dir / "log.txt"), 0);
  EXPECT_EQ(upgrade_read(dir / "out.xml"), upgrade_read(model));
  EXPECT_NE(upgrade_read(dir / "log.txt").find("nothing to upgrade"), std::string::npos);
}

}  // namespace
