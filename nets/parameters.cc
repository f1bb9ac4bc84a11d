#include "nets/parameters.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <random>
#include <sstream>

#include <glog/logging.h>

namespace ssli::nets {

int ParameterLayout::AddBlock(const std::string& name) {
  CHECK_EQ(FindBlock(name), -1) << "duplicate parameter block " << name;
  CHECK_LT(static_cast<int>(blocks_.size()), kMaxBlocks) << "too many parameter blocks";
  ParameterBlock block;
  block.name = name;
  block.offset = size_;
  blocks_.push_back(block);
  return static_cast<int>(blocks_.size()) - 1;
}

ParameterId ParameterLayout::Add(const std::string& name, int rows, int cols, Init init,
                                 int fan_in) {
  CHECK(!blocks_.empty()) << "parameter " << name << " added before any block";
  CHECK_EQ(FindParameter(name), -1) << "duplicate parameter " << name;
  CHECK(rows > 0 && cols > 0) << name << ": shape " << rows << " x " << cols;
  if (init == Init::kKaimingUniform || init == Init::kFanInUniform) {
    CHECK_GT(fan_in, 0) << name << ": uniform init needs fan_in";
  }
  ParameterInfo info;
  info.name = name;
  info.block = static_cast<int>(blocks_.size()) - 1;
  info.offset = size_;
  info.rows = rows;
  info.cols = cols;
  info.init = init;
  info.fan_in = fan_in;
  size_ += info.size();
  blocks_.back().size += info.size();
  parameters_.push_back(info);
  return ParameterId{static_cast<int>(parameters_.size()) - 1};
}

int ParameterLayout::FindBlock(const std::string& name) const {
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (blocks_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int ParameterLayout::FindParameter(const std::string& name) const {
  for (size_t i = 0; i < parameters_.size(); ++i) {
    if (parameters_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string ParameterLayout::Summary() const {
  std::ostringstream s;
  for (const ParameterBlock& b : blocks_) {
    s << std::left << std::setw(12) << b.name << std::right << std::setw(10) << b.size << "\n";
  }
  s << std::left << std::setw(12) << "total" << std::right << std::setw(10) << size_ << "\n";
  return s.str();
}

template <typename T>
Parameters<T>::Parameters(const ParameterLayout& layout)
    : layout_(&layout), values_(layout.size(), T(0)), gradients_(layout.size(), T(0)) {}

template <typename T>
void Parameters<T>::Initialize(uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (const ParameterInfo& p : layout_->parameters()) {
    T* v = values_.data() + p.offset;
    switch (p.init) {
      case Init::kZeros:
        std::fill(v, v + p.size(), T(0));
        break;
      case Init::kOnes:
        std::fill(v, v + p.size(), T(1));
        break;
      case Init::kKaimingUniform:
      case Init::kFanInUniform: {
        const double bound = 1.0 / std::sqrt(static_cast<double>(p.fan_in));
        for (int64_t i = 0; i < p.size(); ++i) {
          const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
          v[i] = static_cast<T>(bound * (2.0 * u - 1.0));
        }
        break;
      }
    }
  }
}

template <typename T>
template <typename U>
void Parameters<T>::CopyValuesFrom(const Parameters<U>& other) {
  CHECK_EQ(other.size(), size()) << "parameter layouts differ";
  for (int64_t i = 0; i < size(); ++i) values_[i] = static_cast<T>(other.values()[i]);
}

template <typename T>
std::span<T> Parameters<T>::block_values(int block) {
  const ParameterBlock& b = layout_->blocks().at(block);
  return std::span<T>(values_.data() + b.offset, b.size);
}

template <typename T>
std::span<T> Parameters<T>::block_gradients(int block) {
  const ParameterBlock& b = layout_->blocks().at(block);
  return std::span<T>(gradients_.data() + b.offset, b.size);
}

template <typename T>
std::span<const T> Parameters<T>::block_gradients(int block) const {
  const ParameterBlock& b = layout_->blocks().at(block);
  return std::span<const T>(gradients_.data() + b.offset, b.size);
}

template <typename T>
Var<T> Parameters<T>::OnTape(Tape<T>* tape, ParameterId id) const {
  const ParameterInfo& p = layout_->info(id);
  T* gradients = tape->parameter_gradients() ? tape->parameter_gradients() : gradients_.data();
  return tape->Parameter(const_cast<T*>(values_.data()) + p.offset, gradients + p.offset, p.rows,
                         p.cols);
}

template <typename T>
void Parameters<T>::ZeroGradients() {
  std::fill(gradients_.begin(), gradients_.end(), T(0));
}

template <typename T>
void Parameters<T>::MaskGradients(const BlockMask& mask) {
  for (size_t b = 0; b < layout_->blocks().size(); ++b) {
    if (mask.Allows(static_cast<int>(b))) continue;
    std::span<T> g = block_gradients(static_cast<int>(b));
    std::fill(g.begin(), g.end(), T(0));
  }
}

template <typename T>
double Parameters<T>::BlockGradientNorm(int block) const {
  double s = 0;
  for (T g : block_gradients(block)) s += static_cast<double>(g) * g;
  return std::sqrt(s);
}

template class Parameters<float>;
template class Parameters<double>;
template void Parameters<float>::CopyValuesFrom(const Parameters<double>&);
template void Parameters<double>::CopyValuesFrom(const Parameters<float>&);
template void Parameters<float>::CopyValuesFrom(const Parameters<float>&);
template void Parameters<double>::CopyValuesFrom(const Parameters<double>&);

}  // namespace ssli::nets
