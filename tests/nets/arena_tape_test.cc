// Arena and tape mechanics: alignment, bulk reset without new allocation,
// first-write adjoints, pruned sweeps and block masks.
#include <cstdint>

#include <gtest/gtest.h>

#include "nets/arena.h"
#include "nets/ops_basic.h"
#include "nets/ops_linear.h"
#include "nets/tape.h"

namespace ssli::nets {
namespace {

TEST(ArenaTest, AlignsAndReusesMemoryAfterReset) {
  Arena arena(256);
  for (int i = 0; i < 10; ++i) {
    void* p = arena.Allocate(100 + i);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % Arena::kAlignment, 0u);
  }
  // Each piece rounds up to 128 bytes; blocks of 256, 512 and 1024 bytes hold
  // 2, 4 and 4 pieces.
  EXPECT_EQ(arena.bytes_used(), 10u * 128);
  EXPECT_EQ(arena.bytes_reserved(), 256u + 512u + 1024u);
  arena.Reset();
  EXPECT_EQ(arena.bytes_used(), 0u);
  // The three blocks are kept (their pages stay touched), so the same
  // sequence fits again without adding a block.
  EXPECT_EQ(arena.bytes_reserved(), 1792u);
  for (int i = 0; i < 10; ++i) arena.Allocate(100 + i);
  EXPECT_EQ(arena.bytes_reserved(), 1792u);
  EXPECT_EQ(arena.bytes_used(), 10u * 128);
  EXPECT_EQ(arena.peak_bytes_used(), 10u * 128);
}

TEST(TapeTest, RepeatedStepsAllocateNothingNew) {
  Tape<float> tape;
  float w[4] = {1, 2, 3, 4}, gw[4] = {0, 0, 0, 0};
  size_t reserved = 0;
  for (int step = 0; step < 3; ++step) {
    tape.Reset();
    Var<float> x = tape.Constant(100, 2);
    for (int64_t i = 0; i < x.size(); ++i) x.mutable_value()[i] = 0.01f * i;
    Var<float> loss = Sum(Relu(MatMul(x, tape.Parameter(w, gw, 2, 2))));
    tape.Backward(loss);
    if (step == 1) {
      reserved = tape.memory().reserved_bytes;
    } else if (step == 2) {
      EXPECT_EQ(tape.memory().reserved_bytes, reserved);
    }
  }
}

TEST(TapeTest, AdjointOfReusedValueIsTheSumOfItsUses) {
  Tape<double> tape;
  double a[2] = {2, -3}, ga[2] = {0, 0};
  Var<double> x = tape.Parameter(a, ga, 1, 2);
  // L = sum(x + x + 3x) = 5 sum(x): dL/dx = 5 everywhere.
  Var<double> loss = Sum(Add(Add(x, x), Scale(x, 3.0)));
  tape.Backward(loss);
  EXPECT_DOUBLE_EQ(ga[0], 5);
  EXPECT_DOUBLE_EQ(ga[1], 5);
  // Parameter gradients accumulate over sweeps.
  tape.Backward(loss);
  EXPECT_DOUBLE_EQ(ga[0], 10);
}

TEST(TapeTest, StopGradientAndConstantsReceiveNoAdjoint) {
  Tape<double> tape;
  double a[1] = {2}, ga[1] = {0};
  Var<double> x = tape.Parameter(a, ga, 1, 1);
  Var<double> c = tape.Constant(1, 1);
  c.mutable_value()[0] = 4;
  // L = x * c + stop(x) * x: dL/dx = c + stop(x) = 6 (the stopped factor is a constant).
  Var<double> loss = Add(Mul(x, c), Mul(StopGradient(x), x));
  tape.Backward(loss);
  EXPECT_DOUBLE_EQ(ga[0], 6);
  EXPECT_EQ(c.adjoint(), nullptr);
  EXPECT_FALSE(c.requires_grad());
}

TEST(TapeTest, BlockMaskRunsOnlyAllowedBlocks) {
  // y1 = 2 a (block 0), y2 = 3 y1 * b (block 1); L = y2.
  Tape<double> tape;
  double a[1] = {1.5}, ga[1] = {0}, b[1] = {4}, gb[1] = {0};
  Var<double> pa = tape.Parameter(a, ga, 1, 1);
  Var<double> pb = tape.Parameter(b, gb, 1, 1);
  Var<double> y1, y2;
  {
    Tape<double>::BlockScope scope(&tape, 0);
    y1 = Scale(pa, 2.0);
  }
  {
    Tape<double>::BlockScope scope(&tape, 1);
    y2 = Mul(Scale(y1, 3.0), pb);
  }
  tape.Backward(y2, BlockMask::Only({1}));
  EXPECT_DOUBLE_EQ(gb[0], 3 * 2 * 1.5);  // dL/db = 3 y1
  EXPECT_DOUBLE_EQ(ga[0], 0);            // block 0 is masked out: exactly zero
  tape.Backward(y2);
  EXPECT_DOUBLE_EQ(ga[0], 2 * 3 * 4);  // dL/da = 6 b
  EXPECT_DOUBLE_EQ(gb[0], 2 * 9);
}

TEST(TapeTest, InferenceRecordsNothing) {
  Tape<float> tape;
  tape.set_recording(false);
  float w[1] = {2}, gw[1] = {0};
  Var<float> p = tape.Parameter(w, gw, 1, 1);
  Var<float> y = Relu(Scale(p, 3.0f));
  EXPECT_FALSE(y.requires_grad());
  EXPECT_FLOAT_EQ(y.value()[0], 6);
  EXPECT_EQ(tape.memory().steps, 0);
}

}  // namespace
}  // namespace ssli::nets
