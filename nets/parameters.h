// The network's parameters: one flat vector owned by the model, grouped in
// named blocks, with one gradient vector of the same layout.
//
// A ParameterLayout is built once by the layers' constructors (each layer
// registers its tensors, block by block); Parameters<T> holds the values and
// gradients for that layout in float (training) or double (gradient checks),
// so an optimiser (Ceres included) sees a plain T* of size() values. Every
// block's parameters are contiguous, so a block's values and gradient
// accumulator are slices; per-block gradient norms and masks work on them.
//
// Initialisation follows PyTorch's defaults from a seeded RNG: nn.Linear /
// nn.Conv1d weights Kaiming-uniform with a = sqrt(5), i.e. U(-b, b) with
// b = 1 / sqrt(fan_in), biases U(-b, b) with the same b, GroupNorm weight 1,
// bias 0. Values are drawn in double in registration order, so float and
// double parameters initialised with one seed hold the same numbers.
//
//   ParameterLayout layout;
//   int block = layout.AddBlock("header");
//   ParameterId w = layout.Add("header.out.weight", 60, 128, Init::kKaimingUniform, 128);
//   Parameters<float> params(layout);
//   params.Initialize(/*seed=*/1);
//   Var<float> vw = params.OnTape(&tape, w);
//   ... tape.Backward(loss); params.BlockGradientNorm(block);
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nets/tape.h"

namespace ssli::nets {

enum class Init : uint8_t {
  kZeros,
  kOnes,
  kKaimingUniform,  // PyTorch's default weight init: U(-1/sqrt(fan_in), 1/sqrt(fan_in))
  kFanInUniform,    // PyTorch's default bias init: the same bound
};

struct ParameterId {
  int index = -1;
  bool valid() const { return index >= 0; }
};

struct ParameterInfo {
  std::string name;
  int block = 0;
  int64_t offset = 0;  // into the flat vector
  int rows = 0;
  int cols = 0;
  Init init = Init::kZeros;
  int fan_in = 0;
  int64_t size() const { return static_cast<int64_t>(rows) * cols; }
};

struct ParameterBlock {
  std::string name;
  int64_t offset = 0;
  int64_t size = 0;
};

class ParameterLayout {
 public:
  // Starts a block (id = blocks().size() before the call); later Add()s go
  // into it. Names are unique.
  int AddBlock(const std::string& name);
  // A rows x cols tensor in the current block; fan_in is used by the uniform inits.
  ParameterId Add(const std::string& name, int rows, int cols, Init init, int fan_in = 0);

  int64_t size() const { return size_; }
  const std::vector<ParameterBlock>& blocks() const { return blocks_; }
  const std::vector<ParameterInfo>& parameters() const { return parameters_; }
  const ParameterInfo& info(ParameterId id) const { return parameters_.at(id.index); }
  // Index of the named block / parameter, or -1.
  int FindBlock(const std::string& name) const;
  int FindParameter(const std::string& name) const;
  // "block  count" lines and the total.
  std::string Summary() const;

 private:
  std::vector<ParameterBlock> blocks_;
  std::vector<ParameterInfo> parameters_;
  int64_t size_ = 0;
};

template <typename T>
class Parameters {
 public:
  // Zero values and gradients; the layout must outlive this object.
  explicit Parameters(const ParameterLayout& layout);

  void Initialize(uint64_t seed);
  // Copies values from parameters of another precision (same layout).
  template <typename U>
  void CopyValuesFrom(const Parameters<U>& other);

  const ParameterLayout& layout() const { return *layout_; }
  int64_t size() const { return static_cast<int64_t>(values_.size()); }
  T* values() { return values_.data(); }
  const T* values() const { return values_.data(); }
  T* gradients() { return gradients_.data(); }
  const T* gradients() const { return gradients_.data(); }
  std::span<T> block_values(int block);
  std::span<T> block_gradients(int block);
  std::span<const T> block_gradients(int block) const;

  // A leaf for `id` on the tape; its adjoint accumulates into gradients(), or
  // into tape->parameter_gradients() when that is set.
  Var<T> OnTape(Tape<T>* tape, ParameterId id) const;

  void ZeroGradients();
  // Zeroes the gradient of every block `mask` does not allow.
  void MaskGradients(const BlockMask& mask);
  double BlockGradientNorm(int block) const;

 private:
  const ParameterLayout* layout_;
  std::vector<T> values_;
  // Mutable: a const model forward hands out leaves whose adjoint is here.
  mutable std::vector<T> gradients_;
};

extern template class Parameters<float>;
extern template class Parameters<double>;

}  // namespace ssli::nets
