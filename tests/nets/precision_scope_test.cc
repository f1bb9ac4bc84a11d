// Precision by op (nets/precision.h, nets/tape.h): a PrecisionScope sets the
// precision of its thread's products only, an op recorded inside it runs its
// backward products in the same precision wherever the sweep runs, and under
// bf16 the header's confidence branch computes exactly what an all-float32
// run computes from the same inputs while every other product still rounds.
#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "nets/header.h"
#include "nets/kernels/kernels.h"
#include "nets/ops_linear.h"
#include "nets/ops_rows.h"
#include "nets/precision.h"
#include "tests/nets/bfloat16_testing.h"

namespace ssli::nets {
namespace {

using kernels::GemmPrecision;
using testing::ScopedGemmPrecision;

std::vector<float> Random(int64_t size, unsigned seed, float scale = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(-scale, scale);
  std::vector<float> v(size);
  for (float& x : v) x = uniform(rng);
  return v;
}

bool SameBits(const float* a, const float* b, int64_t n) {
  return std::memcmp(a, b, sizeof(float) * n) == 0;
}
bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && SameBits(a.data(), b.data(), static_cast<int64_t>(a.size()));
}

std::vector<float> Values(const Var<float>& v) {
  return std::vector<float>(v.value(), v.value() + v.size());
}

TEST(PrecisionScopeTest, SetsThisThreadsPrecisionOnlyAndNests) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  ScopedGemmPrecision bf16(GemmPrecision::kBfloat16);
  EXPECT_TRUE(kernels::GemmRoundsToBfloat16(130));
  {
    const PrecisionScope f32(Precision::kFloat32);
    EXPECT_EQ(PrecisionInUse(), Precision::kFloat32);
    EXPECT_FALSE(kernels::GemmRoundsToBfloat16(130));
    bool other_thread_rounds = false;
    std::thread other([&] { other_thread_rounds = kernels::GemmRoundsToBfloat16(130); });
    other.join();
    EXPECT_TRUE(other_thread_rounds) << "the scope leaked to another thread";
    {
      const PrecisionScope inner(Precision::kBfloat16);
      EXPECT_TRUE(kernels::GemmRoundsToBfloat16(130));
    }
    EXPECT_FALSE(kernels::GemmRoundsToBfloat16(130));
  }
  EXPECT_EQ(PrecisionInUse(), Precision::kBfloat16);
  EXPECT_TRUE(kernels::GemmRoundsToBfloat16(130));
}

// y = x w^T and its gradients for the seed adjoint dy, on a fresh tape:
// recorded inside a scope of `forward` precision (or none), swept inside a
// scope of `sweep` precision (or none), the process precision `process`.
struct LinearRun {
  std::vector<float> y, dx, dw;
};
enum class Scope { kNone, kFloat32, kBfloat16 };
LinearRun RunLinear(GemmPrecision process, Scope forward, Scope sweep) {
  const int rows = 50, in = 40, out = 24;
  std::vector<float> x = Random(rows * in, 1), w = Random(out * in, 2), dy = Random(rows * out, 3);
  LinearRun run{{}, std::vector<float>(rows * in, 0), std::vector<float>(out * in, 0)};
  ScopedGemmPrecision process_precision(process);
  auto scoped = [](Scope s, auto&& body) {
    if (s == Scope::kNone) return body();
    const PrecisionScope scope(s == Scope::kFloat32 ? Precision::kFloat32 : Precision::kBfloat16);
    return body();
  };
  Tape<float> tape;
  const Var<float> y = scoped(forward, [&] {
    return Linear(tape.Parameter(x.data(), run.dx.data(), rows, in),
                  tape.Parameter(w.data(), run.dw.data(), out, in));
  });
  run.y = Values(y);
  scoped(sweep, [&] { tape.BackwardFrom(y, dy.data()); });
  return run;
}

// The output and both gradients, bit for bit.
bool SameRun(const LinearRun& a, const LinearRun& b) {
  return SameBits(a.y, b.y) && SameBits(a.dx, b.dx) && SameBits(a.dw, b.dw);
}

TEST(PrecisionScopeTest, AnOpsBackwardRunsInThePrecisionOfItsForward) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  const LinearRun f32 = RunLinear(GemmPrecision::kFloat32, Scope::kNone, Scope::kNone);
  const LinearRun bf16 = RunLinear(GemmPrecision::kBfloat16, Scope::kNone, Scope::kNone);
  ASSERT_FALSE(SameBits(f32.y, bf16.y));  // the products round under bf16
  ASSERT_FALSE(SameBits(f32.dx, bf16.dx));
  ASSERT_FALSE(SameBits(f32.dw, bf16.dw));
  // Recorded in a float32 scope under bf16, swept outside it: float32 throughout.
  EXPECT_TRUE(SameRun(RunLinear(GemmPrecision::kBfloat16, Scope::kFloat32, Scope::kNone), f32));
  // Recorded at bf16, swept inside a float32 scope: the backward keeps bf16.
  EXPECT_TRUE(SameRun(RunLinear(GemmPrecision::kBfloat16, Scope::kNone, Scope::kFloat32), bf16));
  // And the other way round under a float32 process.
  EXPECT_TRUE(SameRun(RunLinear(GemmPrecision::kFloat32, Scope::kBfloat16, Scope::kNone), bf16));
}

// One header forward and two sweeps at process precision `process`, with
// the endpoints fixed (so the confidence branch's inputs do not depend on
// the regression) and a product `after` (actors w_after^T) recorded after
// the header. Sweep 1 seeds reg, cls and after at once (so the sweep runs
// rounded steps before and after the confidence branch's); sweep 2 seeds
// cls alone (the branch's gradient into the actors).
struct HeaderRun {
  std::vector<float> reg, cls, after, after_want;
  std::vector<float> gradients, w_after_gradient, w_after_gradient_want, actors_gradient;
};
constexpr int kActors = 24, kWidth = 32, kAfter = 16;

HeaderRun RunHeader(GemmPrecision process) {
  ScopedGemmPrecision process_precision(process);
  NetConfig config;
  config.actor_width = kWidth;
  ParameterLayout layout;
  layout.AddBlock("header");
  const Header header(&layout, "header", config);
  Parameters<float> p(layout);
  p.Initialize(7);
  const int modes = config.num_modes;
  std::vector<float> actors = Random(kActors * kWidth, 11), ctrs = Random(kActors * 2, 12, 40),
                     endpoints = Random(kActors * modes * 2, 13, 40),
                     w_after = Random(kAfter * kWidth, 14);
  std::vector<float> actors_gradient(actors.size(), 0), w_after_gradient(w_after.size(), 0);
  Tape<float> tape;
  const Var<float> actor_leaf =
      tape.Parameter(actors.data(), actors_gradient.data(), kActors, kWidth);
  const HeaderOutputs<float> out =
      header.Forward(p, actor_leaf, tape.Constant(kActors, 2, ctrs.data()),
                     tape.Constant(kActors * modes, 2, endpoints.data()));
  const Var<float> after =
      Linear(actor_leaf, tape.Parameter(w_after.data(), w_after_gradient.data(), kAfter, kWidth));
  HeaderRun run;
  run.reg = Values(out.reg);
  run.cls = Values(out.cls);
  run.after = Values(after);
  run.after_want.resize(kActors * kAfter);
  kernels::Gemm(false, true, kActors, kAfter, kWidth, 1.0f, actors.data(), kWidth, w_after.data(),
                kWidth, 0.0f, run.after_want.data(), kAfter);

  const Var<float> all = ConcatColumns({out.reg, out.cls, after});
  const std::vector<float> seed = Random(all.size(), 15);
  tape.BackwardFrom(all, seed.data());
  run.gradients.assign(p.gradients(), p.gradients() + p.size());
  run.w_after_gradient = w_after_gradient;
  // d w_after = dafter^T actors, dafter = the seed's last kAfter columns.
  std::vector<float> dafter(kActors * kAfter);
  for (int r = 0; r < kActors; ++r) {
    std::memcpy(&dafter[r * kAfter], &seed[(r + 1) * all.cols() - kAfter], sizeof(float) * kAfter);
  }
  run.w_after_gradient_want.assign(w_after.size(), 0.0f);  // accumulated into, as a leaf
  kernels::Gemm(true, false, kAfter, kWidth, kActors, 1.0f, dafter.data(), kAfter, actors.data(),
                kWidth, 1.0f, run.w_after_gradient_want.data(), kWidth);

  std::fill(actors_gradient.begin(), actors_gradient.end(), 0.0f);
  tape.BackwardFrom(out.cls, Random(out.cls.size(), 16).data());
  run.actors_gradient = actors_gradient;
  return run;
}

bool InConfidenceBranch(const std::string& name) {
  return name.rfind("header.att_dest.", 0) == 0 || name.rfind("header.cls.", 0) == 0;
}

TEST(HeaderPrecisionTest, ConfidenceBranchIsFloat32UnderBfloat16AndNothingElse) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  const HeaderRun f32 = RunHeader(GemmPrecision::kFloat32);
  const HeaderRun bf16 = RunHeader(GemmPrecision::kBfloat16);
  // The confidence branch: forward and gradients of an all-float32 run.
  EXPECT_TRUE(SameBits(bf16.cls, f32.cls));
  EXPECT_TRUE(SameBits(bf16.actors_gradient, f32.actors_gradient));
  // The regression, and a product recorded after the header, still round.
  EXPECT_FALSE(SameBits(bf16.reg, f32.reg));
  EXPECT_FALSE(SameBits(bf16.after, f32.after));
  EXPECT_TRUE(SameBits(bf16.after, bf16.after_want));
  EXPECT_TRUE(SameBits(bf16.w_after_gradient, bf16.w_after_gradient_want));
  EXPECT_FALSE(SameBits(bf16.w_after_gradient, f32.w_after_gradient));

  NetConfig config;
  config.actor_width = kWidth;
  ParameterLayout layout;
  layout.AddBlock("header");
  const Header header(&layout, "header", config);
  int branch = 0, rest = 0;
  for (const ParameterInfo& info : layout.parameters()) {
    const float* got = bf16.gradients.data() + info.offset;
    const float* want = f32.gradients.data() + info.offset;
    if (InConfidenceBranch(info.name)) {
      ++branch;
      EXPECT_TRUE(SameBits(got, want, info.size())) << info.name;
    } else if (info.rows > 1 && info.cols > 1) {  // the regression's weights
      ++rest;
      EXPECT_FALSE(SameBits(got, want, info.size())) << info.name << " not rounded";
    }
  }
  EXPECT_GE(branch, 10);
  EXPECT_EQ(rest, 3);  // linear1, linear2 and the output weight of the K modes
}

}  // namespace
}  // namespace ssli::nets
