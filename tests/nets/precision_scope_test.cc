// Precision by op (nets/precision.h, nets/tape.h): a PrecisionScope sets the
// precision of its thread's products only, an op recorded inside it runs its
// backward products in the same precision wherever the sweep runs, and under
// bf16 the header computes exactly what an all-float32 run computes from the
// same inputs while every product before and after it still rounds.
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

// A product y = x w^T of the test on the tape, outside the header: its
// output and weight gradient, and both computed directly at the process
// precision (kernels::Gemm) from x, w and the adjoint dy the sweep seeds.
struct OuterProduct {
  std::vector<float> w, w_gradient;
  Var<float> y;
  std::vector<float> y_value, y_want, w_gradient_got, w_gradient_want;

  void Record(Tape<float>* tape, const Var<float>& x, int out, unsigned seed) {
    w = Random(out * x.cols(), seed);
    w_gradient.assign(w.size(), 0.0f);
    y = Linear(x, tape->Parameter(w.data(), w_gradient.data(), out, x.cols()));
    y_value.assign(y.value(), y.value() + y.size());
    y_want.resize(y.size());
    kernels::Gemm(false, true, x.rows(), out, x.cols(), 1.0f, x.value(), x.cols(), w.data(),
                  x.cols(), 0.0f, y_want.data(), out);
  }
  // After the sweep: dy is the seed's columns [first, first + out) of a seed
  // with `seed_cols` columns.
  void Check(const Var<float>& x, const std::vector<float>& seed, int seed_cols, int first) {
    const int rows = x.rows(), out = y.cols(), in = x.cols();
    std::vector<float> dy(static_cast<size_t>(rows) * out);
    for (int r = 0; r < rows; ++r) {
      std::memcpy(&dy[r * out], &seed[r * seed_cols + first], sizeof(float) * out);
    }
    w_gradient_got = w_gradient;
    w_gradient_want.assign(w.size(), 0.0f);  // accumulated into, as a leaf
    kernels::Gemm(true, false, out, in, rows, 1.0f, dy.data(), out, x.value(), in, 1.0f,
                  w_gradient_want.data(), in);
  }
};

// One header forward and two sweeps at process precision `process`, with
// the endpoints fixed (so the confidence branch's inputs do not depend on
// the regression), a product `before` recorded before the header and one
// `after` recorded after it (x = the actors for both). Sweep 1 seeds
// before, reg, cls and after at once (so the sweep runs rounded steps before
// and after the header's); sweep 2 seeds reg and cls (the header's gradient
// into the actors).
struct HeaderRun {
  std::vector<float> reg, cls, gradients, actors_gradient;
  OuterProduct before, after;
};
constexpr int kActors = 24, kWidth = 32, kBefore = 12, kAfter = 16;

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
                     endpoints = Random(kActors * modes * 2, 13, 40);
  std::vector<float> actors_gradient(actors.size(), 0);
  Tape<float> tape;
  const Var<float> actor_leaf =
      tape.Parameter(actors.data(), actors_gradient.data(), kActors, kWidth);
  HeaderRun run;
  run.before.Record(&tape, actor_leaf, kBefore, 14);
  const HeaderOutputs<float> out =
      header.Forward(p, actor_leaf, tape.Constant(kActors, 2, ctrs.data()),
                     tape.Constant(kActors * modes, 2, endpoints.data()));
  run.after.Record(&tape, actor_leaf, kAfter, 15);
  run.reg = Values(out.reg);
  run.cls = Values(out.cls);

  const Var<float> all = ConcatColumns({run.before.y, out.reg, out.cls, run.after.y});
  const std::vector<float> seed = Random(all.size(), 16);
  tape.BackwardFrom(all, seed.data());
  run.gradients.assign(p.gradients(), p.gradients() + p.size());
  run.before.Check(actor_leaf, seed, all.cols(), 0);
  run.after.Check(actor_leaf, seed, all.cols(), all.cols() - kAfter);

  std::fill(actors_gradient.begin(), actors_gradient.end(), 0.0f);
  const Var<float> outputs = ConcatColumns({out.reg, out.cls});
  tape.BackwardFrom(outputs, Random(outputs.size(), 17).data());
  run.actors_gradient = actors_gradient;
  return run;
}

TEST(HeaderPrecisionTest, WholeHeaderIsFloat32UnderBfloat16AndNothingElse) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  const HeaderRun f32 = RunHeader(GemmPrecision::kFloat32);
  const HeaderRun bf16 = RunHeader(GemmPrecision::kBfloat16);
  // The header: the forward and gradients of an all-float32 run.
  EXPECT_TRUE(SameBits(bf16.reg, f32.reg));
  EXPECT_TRUE(SameBits(bf16.cls, f32.cls));
  EXPECT_TRUE(SameBits(bf16.actors_gradient, f32.actors_gradient));
  ASSERT_EQ(bf16.gradients.size(), f32.gradients.size());
  NetConfig config;
  config.actor_width = kWidth;
  ParameterLayout layout;
  layout.AddBlock("header");
  const Header header(&layout, "header", config);
  int matrices = 0;
  for (const ParameterInfo& info : layout.parameters()) {
    EXPECT_TRUE(SameBits(bf16.gradients.data() + info.offset, f32.gradients.data() + info.offset,
                         info.size()))
        << info.name;
    if (info.rows > 1 && info.cols > 1) ++matrices;
  }
  // The K modes' linear1, linear2 and output weights; AttDest's dist.0, dist.2
  // and agt; cls.0's two (cls.1's is a row).
  EXPECT_EQ(matrices, 8);
  // Products recorded before and after the header still round, forward and
  // backward (the scope neither leaks nor stays set in the sweep).
  for (const OuterProduct* product : {&bf16.before, &bf16.after}) {
    EXPECT_TRUE(SameBits(product->y_value, product->y_want));
    EXPECT_TRUE(SameBits(product->w_gradient_got, product->w_gradient_want));
  }
  EXPECT_FALSE(SameBits(bf16.before.y_value, f32.before.y_value));
  EXPECT_FALSE(SameBits(bf16.after.y_value, f32.after.y_value));
  EXPECT_FALSE(SameBits(bf16.before.w_gradient_got, f32.before.w_gradient_got));
  EXPECT_FALSE(SameBits(bf16.after.w_gradient_got, f32.after.w_gradient_got));
}

}  // namespace
}  // namespace ssli::nets
