// Finite-difference gradient checks for tape functions (tests only).
//
// CheckTapeGradients(f, inputs) evaluates L = sum(R .* f(inputs)) for a fixed
// random R (entries of size ~1/sqrt(#outputs), so L is O(1)), takes its gradient by one backward
// sweep, and compares every input element's derivative with a fourth-order central difference
// (-L(2h) + 8L(h) - 8L(-h) + L(-2h)) / 12h in double precision.
//
//   auto f = [](Tape<double>* t, std::span<const Var<double>> in) { return Relu(in[0]); };
//   EXPECT_TRUE(CheckTapeGradients(f, {RandomMatrix(3, 4, 1)}));
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nets/tape.h"

namespace ssli::nets::test {

// A row-major matrix of test values.
struct TestMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> values;
};

// Uniform in [lo, hi), deterministic in `seed`.
TestMatrix RandomMatrix(int rows, int cols, uint64_t seed, double lo = -1.0, double hi = 1.0);

using TapeFunction = std::function<Var<double>(Tape<double>*, std::span<const Var<double>>)>;

struct GradientCheckOptions {
  double step = 1e-5;             // h
  double tolerance = 1e-6;        // on |fd - g| / max(|fd|, |g|, floor)
  double floor = 1e-3;            // derivatives below this are compared absolutely
  uint64_t seed = 7;              // of the output weights R
  std::vector<bool> check_input;  // empty = all; else one flag per input
};

// Success, or a message naming the worst element and both derivatives.
::testing::AssertionResult CheckTapeGradients(const TapeFunction& f, std::vector<TestMatrix> inputs,
                                              const GradientCheckOptions& options = {});

// Largest relative error |a - b| / max(|a|, |b|, floor) over two arrays.
double MaxRelativeError(std::span<const double> a, std::span<const double> b, double floor);

}  // namespace ssli::nets::test

#include "nets/parameters.h"

namespace ssli::nets::test {

using LayerFunction = std::function<Var<double>(const Parameters<double>&, Tape<double>*,
                                                std::span<const Var<double>>)>;

struct LayerCheckOptions {
  GradientCheckOptions gradient;
  uint64_t parameter_seed = 3;  // parameters: PyTorch init plus U(-0.3, 0.3) noise
  int max_parameters = 400;     // parameters checked (an evenly spread subset if more)
};

// Checks d(sum(R .* f(params, inputs))) with respect to the inputs and to
// (a subset of) the parameters of `layout`.
::testing::AssertionResult CheckLayerGradients(const ParameterLayout& layout,
                                               const LayerFunction& f,
                                               std::vector<TestMatrix> inputs,
                                               const LayerCheckOptions& options = {});

// Parameters for `layout` with PyTorch init plus U(-0.3, 0.3) noise (so norm
// weights are not all 1 and biases not all 0).
void RandomizeParameters(uint64_t seed, Parameters<double>* params);

}  // namespace ssli::nets::test
