// The paper's variants by name (solver/net_variant.h).
#include "solver/net_variant.h"

#include <gtest/gtest.h>

namespace ssli::solver {
namespace {

using Tasks = std::array<bool, 4>;

TEST(NetVariantTest, PretextTaskLists) {
  Tasks tasks;
  std::string error;
  ASSERT_TRUE(ParsePretextTasks("none", &tasks, &error));
  EXPECT_EQ(tasks, (Tasks{false, false, false, false}));
  ASSERT_TRUE(ParsePretextTasks("", &tasks, &error));
  EXPECT_EQ(tasks, (Tasks{false, false, false, false}));
  ASSERT_TRUE(ParsePretextTasks("all", &tasks, &error));
  EXPECT_EQ(tasks, (Tasks{true, true, true, true}));
  ASSERT_TRUE(ParsePretextTasks("ti,rg", &tasks, &error));
  EXPECT_EQ(tasks, (Tasks{true, false, false, true}));
  ASSERT_TRUE(ParsePretextTasks("dm", &tasks, &error));
  EXPECT_EQ(tasks, (Tasks{false, false, true, false}));
  EXPECT_FALSE(ParsePretextTasks("rg,xy", &tasks, &error));
  EXPECT_NE(error.find("unknown task 'xy'"), std::string::npos) << error;
  EXPECT_FALSE(ParsePretextTasks("cd,cd", &tasks, &error));
  EXPECT_NE(error.find("named twice"), std::string::npos) << error;
  EXPECT_FALSE(ParsePretextTasks(",rg", &tasks, &error));
  EXPECT_NE(error.find("unknown task ''"), std::string::npos) << error;
}

TEST(NetVariantTest, VariantsSetA2aHeadsAndLosses) {
  nets::NetConfig config;
  losses::LossWeights weights;
  std::string error;
  ASSERT_TRUE(MakeNetVariant("no_a2a", "rg,cd", &config, &weights, &error));
  EXPECT_FALSE(config.use_a2a);
  EXPECT_EQ(config.pretext, (Tasks{true, true, false, false}));
  EXPECT_EQ(weights.enabled, (Tasks{true, true, false, false}));
  EXPECT_EQ(weights.lambda, (std::array<double, 4>{1, 1, 1, 1}));
  ASSERT_TRUE(MakeNetVariant("baseline", "none", &config, &weights, &error));
  EXPECT_TRUE(config.use_a2a);
  EXPECT_EQ(config.pretext, (Tasks{false, false, false, false}));
  EXPECT_FALSE(MakeNetVariant("a2a_only", "none", &config, &weights, &error));
  EXPECT_NE(error.find("baseline or no_a2a"), std::string::npos) << error;
}

TEST(NetVariantTest, Width) {
  nets::NetConfig config;
  std::string error;
  ASSERT_TRUE(SetNetWidth(32, &config, &error));
  EXPECT_EQ(config.actor_channels, (std::vector<int>{8, 16, 32}));
  EXPECT_EQ(config.actor_width, 32);
  EXPECT_EQ(config.map_width, 32);
  EXPECT_EQ(config.pretext_width, 32);
  EXPECT_TRUE(config.IsValid(&error)) << error;
  EXPECT_FALSE(SetNetWidth(30, &config, &error));
  EXPECT_FALSE(SetNetWidth(0, &config, &error));
}

}  // namespace
}  // namespace ssli::solver
