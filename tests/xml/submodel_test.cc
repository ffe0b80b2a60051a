// Hierarchical models: a model file used as a component, with parameters passed in and ports.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "xml/model_file.h"

namespace drillbond::xml {
namespace {

namespace fs = std::filesystem;

class Submodel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("drillbond_submodel_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // An R-C branch on a 1-junction, exposed through port "in"; R and C are its parameters.
    write("branch.xml", R"(<model name="branch">
      <parameter name="R" value="1"/>
      <parameter name="C" value="1"/>
      <element id="j" type="1"/>
      <element id="r" type="R" resistance="R"/>
      <element id="c" type="C" compliance="C"/>
      <bond from="j" to="r"/><bond from="j" to="c"/>
      <port name="in" element="j"/>
    </model>)");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

TEST_F(Submodel, ParametersPassAndPortsConnect) {
  const auto top = write("top.xml", R"(<model name="top">
    <parameter name="Rtop" value="4"/>
    <element id="V" type="Se" value="2"/>
    <component id="b" type="model" file="branch.xml" R="Rtop" C="0.5"/>
    <connect from="V" to="b.in"/>
    <probe name="q" element="b.c" quantity="state"/>
  </model>)");
  auto built = load_file(top);
  ASSERT_EQ(built.model->physical_state_count(), 1u);
  // q' = (V - q/C) / R with R = 4, C = 0.5: at q = 0.25, q' = (2 - 0.5)/4.
  const double x[] = {0.25, 0, 0};
  double xd[3];
  built.model->derivatives(0, x, xd);
  EXPECT_NEAR(xd[0], 1.5 / 4.0, 1e-15);
  EXPECT_TRUE(built.model->topology().find("b.r").has_value());
}

TEST_F(Submodel, SelfInclusionAndUnknownPortAreErrors) {
  const auto self = write("self.xml", R"(<model name="self">
    <component id="again" type="model" file="self.xml"/>
  </model>)");
  try {
    load_file(self);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("includes itself"), std::string::npos) << e.what();
  }
  const auto top = write("top2.xml", R"(<model name="top2">
    <element id="V" type="Se" value="2"/>
    <component id="b" type="model" file="branch.xml"/>
    <connect from="V" to="b.out"/>
  </model>)");
  try {
    load_file(top);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("top2.xml:4: error: connect to: included model 'b' has no port 'out'"),
              std::string::npos)
        << e.what();
  }
  const auto badparam = write("top3.xml", R"(<model name="top3">
    <component id="b" type="model" file="branch.xml" Q="1"/>
  </model>)");
  try {
    load_file(badparam);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'Q'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace drillbond::xml
