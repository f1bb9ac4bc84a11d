// WithoutActors (solver/scene_edit.h): the listed rows leave, the target and
// the others stay in order with all their values; the rest of the scene stays.
#include "solver/scene_edit.h"

#include <gtest/gtest.h>

namespace ssli::solver {
namespace {

io::SceneTensors FourActors() {
  io::SceneTensors t;
  t.name = "s";
  t.city = "MIA";
  const int n = 4;
  t.track_id = {"t", "a", "b", "c"};
  t.agent_class.assign(n, io::AgentClass::kUnknown);
  t.object_type.assign(n, io::ObjectType::kOthers);
  t.past.resize(n, 60);
  t.ctrs.resize(n, 2);
  t.future.resize(n, 60);
  t.future_valid.resize(n, 30);
  for (int r = 0; r < n; ++r) {
    t.past.row(r).setConstant(r + 0.5f);
    t.ctrs.row(r).setConstant(10.0f * r);
    t.future.row(r).setConstant(-1.0f * r);
    t.future_valid.row(r).setConstant(r % 2);
  }
  return t;
}

TEST(SceneEditTest, RemovesTheListedRowsOnly) {
  const io::SceneTensors scene = FourActors();
  const io::SceneTensors cut = WithoutActors(scene, {0, 2, 7});  // 0 and 7 ignored
  ASSERT_EQ(cut.num_actors(), 3);
  EXPECT_EQ(cut.track_id, (std::vector<std::string>{"t", "a", "c"}));
  const int from[] = {0, 1, 3};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(cut.past.row(i), scene.past.row(from[i]));
    EXPECT_EQ(cut.ctrs.row(i), scene.ctrs.row(from[i]));
    EXPECT_EQ(cut.future.row(i), scene.future.row(from[i]));
    EXPECT_EQ(cut.future_valid.row(i), scene.future_valid.row(from[i]));
  }
  EXPECT_EQ(cut.name, "s");
  EXPECT_EQ(cut.city, "MIA");
  EXPECT_EQ(WithoutActors(scene, {}).track_id, scene.track_id);
}

}  // namespace
}  // namespace ssli::solver
