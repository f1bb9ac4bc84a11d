// ActorNet and MapNet at small widths: finite-difference gradients with
// respect to their inputs and every parameter.
#include <random>

#include <gtest/gtest.h>

#include "nets/actor_net.h"
#include "nets/map_net.h"
#include "tests/nets/gradient_check.h"
#include "tests/nets/model_fixture.h"

namespace ssli::nets {
namespace {

using test::CheckLayerGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;
using P = Parameters<double>;

TEST(EncodersTest, ActorNetGradients) {
  NetConfig config;
  config.actor_channels = {2, 3, 4};
  config.actor_width = 3;
  ParameterLayout layout;
  layout.AddBlock("actor_net");
  ActorNet net(&layout, "actor_net", config);
  const auto past = RandomMatrix(2 * 20, 3, 61, -1, 1);  // 2 actors, time-major
  test::LayerCheckOptions options;
  options.max_parameters = 300;
  EXPECT_TRUE(CheckLayerGradients(
      layout, [&](const P& p, Tape<double>*, In in) { return net.Forward(p, in[0]); }, {past},
      options));
}

TEST(EncodersTest, MapNetGradients) {
  NetConfig config;
  config.map_width = 3;
  ParameterLayout layout;
  layout.AddBlock("map_net");
  MapNet net(&layout, "map_net", config);
  const io::SceneTensors scene = test::SmallScene(1, 40, 62);
  const int m = scene.graph.num_nodes();
  ASSERT_GT(m, 10);
  ASSERT_GT(scene.graph.pre[4].size(), 0);  // 16-hop relations exist
  ASSERT_GT(scene.graph.left.size() + scene.graph.right.size(), 0);
  // Node inputs as doubles, to perturb them.
  test::TestMatrix ctrs{m, 2, {}}, feats{m, 2, {}};
  for (int i = 0; i < m; ++i) {
    for (int c = 0; c < 2; ++c) {
      ctrs.values.push_back(scene.graph.ctrs(i, c));
      feats.values.push_back(scene.graph.feats(i, c));
    }
  }
  test::LayerCheckOptions options;
  options.max_parameters = 300;
  EXPECT_TRUE(CheckLayerGradients(
      layout,
      [&](const P& p, Tape<double>* tape, In in) {
        return net.Forward(p, in[0], in[1], MakeLaneRelations(tape, scene.graph));
      },
      {ctrs, feats}, options));
}

TEST(EncodersTest, MapNetOnAnEmptyGraph) {
  NetConfig config;
  config.map_width = 3;
  ParameterLayout layout;
  layout.AddBlock("map_net");
  MapNet net(&layout, "map_net", config);
  Parameters<double> p(layout);
  p.Initialize(1);
  Tape<double> tape;
  io::LaneGraph empty;
  Var<double> out =
      net.Forward(p, tape.Constant(0, 2), tape.Constant(0, 2), MakeLaneRelations(&tape, empty));
  EXPECT_EQ(out.rows(), 0);
  EXPECT_EQ(out.cols(), 3);
}

}  // namespace
}  // namespace ssli::nets
