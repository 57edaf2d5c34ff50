#include <gtest/gtest.h>

#include <fstream>

#include "leg_controller/controller_params.hpp"

namespace neuroloco {
namespace {

// The defaults are the paper's values (Table 1, Eqs. 1-5).
TEST(ControllerParams, DefaultsAreThePapers) {
  const ControllerParams p = controller_param_table().defaults();
  EXPECT_EQ(p.MI, 0.075);
  EXPECT_EQ(p.w_self, 1.4);
  EXPECT_EQ(p.cpg_bias, 0.01);
  EXPECT_EQ(p.beta, 0.64);
  EXPECT_EQ(p.d, 1.0);
  EXPECT_EQ(p.v, 0.08);
  EXPECT_EQ(p.alpha, 0.55);
  EXPECT_EQ(p.rho, 0.99);
  EXPECT_EQ(p.A_s, 0.993);
  EXPECT_EQ(p.A_f, 0.57);
  EXPECT_EQ(p.B_s, 0.0002);
  EXPECT_EQ(p.B_f, 0.002);
  EXPECT_EQ(p.K, 10.0);
  EXPECT_EQ(p.M, 0.08);
  EXPECT_EQ(p.gamma2_offset, 0.005);
  EXPECT_TRUE(p.learning);
  EXPECT_NO_THROW(controller_param_table().check(p));
  EXPECT_NO_THROW(joint_map_param_table().check(joint_map_param_table().defaults()));
}

TEST(ControllerParams, LoadsFromAFileAndRefusesBadValuesByName) {
  const std::string path = ::testing::TempDir() + "/controller.yaml";
  {
    std::ofstream f(path);
    f << "controller:\n  MI: 0.05\n  beta: 0.5\n";
  }
  const ControllerParams p = controller_param_table().load_file(path);
  EXPECT_EQ(p.MI, 0.05);
  EXPECT_EQ(p.beta, 0.5);
  EXPECT_EQ(p.alpha, 0.55);

  {
    std::ofstream f(path);
    f << "controller:\n  Mi: 0.05\n";
  }
  try {
    controller_param_table().load_file(path);
    FAIL();
  } catch (const ParamError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'controller.MI'"), std::string::npos) << m;
  }
  {
    std::ofstream f(path);
    f << "controller:\n  MI: 0.5\n";
  }
  try {
    controller_param_table().load_file(path);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.MI = 0.5 is out of range [0.02, 0.2]"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(controller_param_table().load_file(path + ".missing"), ParamError);
}

}  // namespace
}  // namespace neuroloco
