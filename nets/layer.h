// The small interface every layer of the network shares (mlpack-style): a
// layer registers its tensors in the model's ParameterLayout when it is
// constructed, under `name` ("a2a.att.0.query"), and later runs its forward
// pass on a tape reading those tensors from a Parameters<T>. Layers hold only
// parameter ids and sizes, so one layer object serves float and double.
//
//   class MyLayer : public Layer {
//    public:
//     MyLayer(ParameterLayout* layout, const std::string& name) : Layer(layout, name) {
//       w_ = layout->Add(name + ".weight", 4, 4, Init::kKaimingUniform, 4);
//       Finish(layout);
//     }
//   };
#pragma once

#include <cstdint>
#include <string>

#include "nets/parameters.h"

namespace ssli::nets {

class Layer {
 public:
  const std::string& name() const { return name_; }
  // Values this layer registered (its sub-layers included).
  int64_t num_parameters() const { return num_parameters_; }

 protected:
  Layer(const ParameterLayout* layout, std::string name)
      : name_(std::move(name)), first_(layout->size()) {}
  // Call at the end of the constructor.
  void Finish(const ParameterLayout* layout) { num_parameters_ = layout->size() - first_; }

 private:
  std::string name_;
  int64_t first_ = 0;
  int64_t num_parameters_ = 0;
};

}  // namespace ssli::nets
