// Forward equivalence with the PyTorch twin (bench/pytorch/ssli_twin.py,
// LaneGCN's reference formulation): the fixture holds a tiny network's
// parameters under ssli's names, three scenes (one without lanes or pairs)
// and the twin's float64 outputs of ActorNet, MapNet, the A2A features, the
// header and the four pretext heads.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "nets/actor_net.h"
#include "nets/map_net.h"
#include "nets/ssli_net.h"
#include "tests/nets/model_fixture.h"

namespace ssli::nets {
namespace {

using nlohmann::json;

json LoadFixture() {
  const std::string path =
      std::string(SSLI_SOURCE_DIR) + "/tests/nets/data/twin_forward_fixture.json";
  std::ifstream in(path);
  CHECK(in) << path << ": cannot open";
  return json::parse(in);
}

io::MatrixXfR Matrix(const json& rows, int cols) {
  io::MatrixXfR m(static_cast<int>(rows.size()), cols);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (int c = 0; c < cols; ++c) m(r, c) = rows[r][c].get<float>();
  }
  return m;
}

io::EdgeList Edges(const json& uv) {
  io::EdgeList e;
  for (const auto& u : uv[0]) e.u.push_back(u.get<int32_t>());
  for (const auto& v : uv[1]) e.v.push_back(v.get<int32_t>());
  return e;
}

io::SceneTensors Scene(const json& s) {
  io::SceneTensors t;
  t.past = Matrix(s["past"], 60);
  t.ctrs = Matrix(s["ctrs"], 2);
  const int n = t.num_actors();
  t.future = io::MatrixXfR::Zero(n, 60);
  t.future_valid = io::MatrixXfR::Zero(n, 30);
  t.graph.ctrs = Matrix(s["graph_ctrs"], 2);
  t.graph.feats = Matrix(s["graph_feats"], 2);
  const int m = t.graph.num_nodes();
  t.graph.turn = io::MatrixXfR::Zero(m, 2);
  t.graph.control = io::MatrixXfR::Zero(m, 1);
  t.graph.intersect = io::MatrixXfR::Zero(m, 1);
  for (int i = 0; i < io::kNumDilations; ++i) {
    t.graph.pre[i] = Edges(s["pre"][i]);
    t.graph.suc[i] = Edges(s["suc"][i]);
  }
  t.graph.left = Edges(s["left"]);
  t.graph.right = Edges(s["right"]);
  return t;
}

NetConfig Config(const json& c) {
  NetConfig config;
  config.actor_channels = c["actor_channels"].get<std::vector<int>>();
  config.actor_blocks_per_group = c["actor_blocks_per_group"];
  config.actor_width = c["actor_width"];
  config.map_width = c["map_width"];
  config.map_blocks = c["map_blocks"];
  config.m2a_blocks = c["m2a_blocks"];
  config.m2a_distance = c["m2a_distance"];
  config.use_a2a = c["use_a2a"];
  config.a2a_blocks = c["a2a_blocks"];
  config.a2a_distance = c["a2a_distance"];
  config.num_modes = c["num_modes"];
  config.future_steps = c["future_steps"];
  config.pretext_width = c["pretext_width"];
  for (const auto& task : c["pretext"]) {
    for (int t = 0; t < interact::kNumPretextTasks; ++t) {
      if (task.get<std::string>() ==
          interact::PretextTaskName(static_cast<interact::PretextTask>(t))) {
        config.pretext[t] = true;
      }
    }
  }
  return config;
}

// Fills every parameter of `layout` from the fixture (names and sizes must match).
void LoadParameters(const json& fixture, Parameters<double>* params) {
  const json& values = fixture["parameters"];
  int loaded = 0;
  for (const ParameterInfo& info : params->layout().parameters()) {
    ASSERT_TRUE(values.contains(info.name)) << info.name;
    const json& v = values[info.name];
    ASSERT_EQ(static_cast<int64_t>(v.size()), info.size()) << info.name;
    for (int64_t i = 0; i < info.size(); ++i)
      params->values()[info.offset + i] = v[i].get<double>();
    ++loaded;
  }
  ASSERT_GT(loaded, 0);
}

void ExpectMatches(const Var<double>& ours, const json& theirs, const std::string& what) {
  ASSERT_EQ(ours.rows(), static_cast<int>(theirs.size())) << what;
  for (int r = 0; r < ours.rows(); ++r) {
    ASSERT_EQ(ours.cols(), static_cast<int>(theirs[r].size())) << what;
    for (int c = 0; c < ours.cols(); ++c) {
      const double expect = theirs[r][c].get<double>();
      ASSERT_NEAR(ours.value(r, c), expect, 1e-9 * (1 + std::abs(expect)))
          << what << " (" << r << ", " << c << ")";
    }
  }
}

class TwinForwardTest : public ::testing::Test {
 protected:
  TwinForwardTest() : fixture_(LoadFixture()), config_(Config(fixture_["config"])) {}
  void SetUp() override {
    std::vector<ActorPair> pairs;  // the fixture's local pairs in batch rows
    int first_row = 0;
    for (const json& s : fixture_["scenes"]) {
      for (const json& p : s["pairs"]) {
        pairs.push_back({first_row + p[0].get<int>(), first_row + p[1].get<int>()});
      }
      tb_.Add(Scene(s));
      first_row += tb_.scenes.back()->num_actors();
    }
    tb_.Collate();
    ASSERT_EQ(tb_.batch.num_scenes(), 3);
    // They are (target, j) for every other actor j: TestBatch's pairs.
    ASSERT_EQ(pairs.size(), tb_.pairs.size());
    for (size_t i = 0; i < pairs.size(); ++i) {
      ASSERT_EQ(pairs[i].target, tb_.pairs[i].target);
      ASSERT_EQ(pairs[i].other, tb_.pairs[i].other);
    }
  }
  json fixture_;
  NetConfig config_;
  test::TestBatch tb_;
};

TEST_F(TwinForwardTest, ActorAndMapBranchesMatchPyTorch) {
  ParameterLayout layout;
  layout.AddBlock("actor_net");
  ActorNet actor_net(&layout, "actor_net", config_);
  layout.AddBlock("map_net");
  MapNet map_net(&layout, "map_net", config_);
  Parameters<double> params(layout);
  LoadParameters(fixture_, &params);
  Tape<double> tape;
  const io::SceneBatch& b = tb_.batch;
  Var<double> past = tape.Constant(b.num_actors() * 20, 3);
  for (int n = 0; n < b.num_actors(); ++n) {
    for (int c = 0; c < 3; ++c) {
      for (int s = 0; s < 20; ++s)
        past.mutable_value()[(n * 20 + s) * 3 + c] = b.past(n, c * 20 + s);
    }
  }
  ExpectMatches(actor_net.Forward(params, past), fixture_["outputs"]["actor_net"], "actor_net");
  const int m = b.graph.num_nodes();
  Var<double> nodes =
      map_net.Forward(params, tape.Constant(m, 2, b.graph.ctrs.data()),
                      tape.Constant(m, 2, b.graph.feats.data()), MakeLaneRelations(&tape, b.graph));
  ExpectMatches(nodes, fixture_["outputs"]["map_net"], "map_net");
}

TEST_F(TwinForwardTest, WholeNetworkMatchesPyTorch) {
  SsliNet net(config_);
  Parameters<double> params(net.layout());
  LoadParameters(fixture_, &params);
  ASSERT_EQ(static_cast<size_t>(net.layout().parameters().size()), fixture_["parameters"].size());
  Tape<double> tape;
  NetOutputs<double> out = net.Forward(params, tb_.batch, tb_.pairs, &tape);
  ExpectMatches(out.actor_features, fixture_["outputs"]["features"], "A2A features");
  ExpectMatches(out.reg, fixture_["outputs"]["reg"], "reg");
  ExpectMatches(out.cls, fixture_["outputs"]["cls"], "cls");
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    const std::string name =
        std::string("pretext_") + interact::PretextTaskName(static_cast<interact::PretextTask>(t));
    ExpectMatches(out.pretext[t], fixture_["outputs"][name], name);
  }
}

}  // namespace
}  // namespace ssli::nets
