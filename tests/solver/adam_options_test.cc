#include "solver/adam_options.h"

#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ssli::solver {
namespace {

using ::testing::HasSubstr;

TEST(AdamOptionsTest, DefaultsAreThePapersAndValid) {
  AdamOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  EXPECT_EQ(o.learning_rate, 1e-3);
  EXPECT_EQ(o.decayed_learning_rate, 1e-4);
  EXPECT_EQ(o.beta1, 0.9);
  EXPECT_EQ(o.beta2, 0.999);
  EXPECT_EQ(o.epsilon, 1e-8);
  EXPECT_EQ(o.batch_size, 32);
}

struct InvalidCase {
  const char* field;
  std::function<void(AdamOptions*)> set;
};

TEST(AdamOptionsTest, EachInvalidFieldIsNamed) {
  const InvalidCase cases[] = {
      {"learning_rate", [](AdamOptions* o) { o->learning_rate = 0; }},
      {"learning_rate", [](AdamOptions* o) { o->learning_rate = std::nan(""); }},
      {"decayed_learning_rate", [](AdamOptions* o) { o->decayed_learning_rate = -1e-4; }},
      {"decay_at_iteration", [](AdamOptions* o) { o->decay_at_iteration = -2; }},
      {"decay_at_epoch", [](AdamOptions* o) { o->decay_at_epoch = -5; }},
      {"beta1", [](AdamOptions* o) { o->beta1 = 1.0; }},
      {"beta2", [](AdamOptions* o) { o->beta2 = -0.1; }},
      {"epsilon", [](AdamOptions* o) { o->epsilon = 0; }},
      {"batch_size", [](AdamOptions* o) { o->batch_size = 0; }},
      {"max_epochs", [](AdamOptions* o) { o->max_epochs = 0; }},
      {"max_iterations", [](AdamOptions* o) { o->max_iterations = -3; }},
      {"max_consecutive_nonfinite", [](AdamOptions* o) { o->max_consecutive_nonfinite = 0; }},
      {"callbacks", [](AdamOptions* o) { o->callbacks.push_back(nullptr); }},
  };
  for (const InvalidCase& c : cases) {
    AdamOptions o;
    c.set(&o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << c.field;
    EXPECT_THAT(error, HasSubstr(std::string("AdamOptions.") + c.field + " = ")) << error;
  }
}

TEST(AdamOptionsTest, JsonRoundTripIsExact) {
  AdamOptions o;
  o.learning_rate = 0.1 + 0.2;  // not representable in few digits
  o.decay_at_iteration = 93000;
  o.decay_at_epoch = 7;
  o.batch_size = 5;
  o.drop_last_batch = true;
  o.shuffle = false;
  o.seed = 0xfedcba9876543210ULL;
  o.max_epochs = 36;
  o.max_iterations = 12345;
  o.max_consecutive_nonfinite = 9;
  AdamOptions back;
  std::string error;
  ASSERT_TRUE(AdamOptionsFromJson(AdamOptionsToJson(o), &back, &error)) << error;
  EXPECT_EQ(AdamOptionsToJson(back), AdamOptionsToJson(o));
  EXPECT_EQ(back.learning_rate, o.learning_rate);
  EXPECT_EQ(back.seed, o.seed);
  EXPECT_EQ(back.decay_at_iteration, 93000);
  EXPECT_FALSE(back.shuffle);
}

TEST(AdamOptionsTest, MalformedJsonIsAnError) {
  AdamOptions o;
  std::string error;
  EXPECT_FALSE(AdamOptionsFromJson("{\"batch_size\": \"many\"}", &o, &error));
  EXPECT_THAT(error, HasSubstr("AdamOptions JSON"));
  EXPECT_FALSE(AdamOptionsFromJson("not json", &o, &error));
}

}  // namespace
}  // namespace ssli::solver
