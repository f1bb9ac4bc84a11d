#include "nets/basic_layers.h"

#include "nets/ops_basic.h"
#include "nets/ops_linear.h"
#include "nets/ops_norm.h"
#include "nets/ops_sequence.h"

namespace ssli::nets {

LinearLayer::LinearLayer(ParameterLayout* layout, const std::string& name, int in, int out,
                         bool bias)
    : Layer(layout, name) {
  weight_ = layout->Add(name + ".weight", out, in, Init::kKaimingUniform, in);
  if (bias) bias_ = layout->Add(name + ".bias", 1, out, Init::kFanInUniform, in);
  Finish(layout);
}

template <typename T>
Var<T> LinearLayer::Forward(const Parameters<T>& p, const Var<T>& x) const {
  Tape<T>* tape = x.tape();
  return Linear(x, p.OnTape(tape, weight_), bias_.valid() ? p.OnTape(tape, bias_) : Var<T>());
}

template <typename T>
Var<T> LinearLayer::ForwardRelu(const Parameters<T>& p, const Var<T>& x) const {
  CHECK(bias_.valid()) << name() << ": ForwardRelu needs a bias";
  Tape<T>* tape = x.tape();
  return LinearRelu(x, p.OnTape(tape, weight_), p.OnTape(tape, bias_));
}

LinearGn::LinearGn(ParameterLayout* layout, const std::string& name, int in, int out, bool relu,
                   Init gamma_init)
    : LinearGn(layout, name + ".linear", name + ".norm", in, out, relu, gamma_init) {}

LinearGn::LinearGn(ParameterLayout* layout, const std::string& linear, const std::string& norm,
                   int in, int out, bool relu, Init gamma_init)
    : Layer(layout, linear), relu_(relu) {
  weight_ = layout->Add(linear + ".weight", out, in, Init::kKaimingUniform, in);
  gamma_ = layout->Add(norm + ".weight", 1, out, gamma_init);
  beta_ = layout->Add(norm + ".bias", 1, out, Init::kZeros);
  Finish(layout);
}

template <typename T>
Var<T> LinearGn::Forward(const Parameters<T>& p, const Var<T>& x, const Var<T>& residual) const {
  SumTerms<T> terms;
  terms.Linear(x, p.OnTape(x.tape(), weight_));
  return ForwardTerms(p, terms, residual);
}

template <typename T>
Var<T> LinearGn::ForwardTerms(const Parameters<T>& p, const SumTerms<T>& terms,
                              const Var<T>& residual) const {
  Tape<T>* tape = terms.tape();
  GroupNormOptions options;
  options.relu = relu_;
  return NormalizedSum(terms, p.OnTape(tape, gamma_), p.OnTape(tape, beta_), options, residual);
}

LinearRes::LinearRes(ParameterLayout* layout, const std::string& name, int in, int out)
    : Layer(layout, name),
      first_(layout, name + ".linear1", name + ".norm1", in, out, /*relu=*/true),
      second_(layout, name + ".linear2", name + ".norm2", out, out, /*relu=*/true) {
  if (in != out) {
    transform_.emplace(layout, name + ".transform.0", name + ".transform.1", in, out,
                       /*relu=*/false);
  }
  Finish(layout);
}

template <typename T>
Var<T> LinearRes::Forward(const Parameters<T>& p, const Var<T>& x) const {
  // relu(norm2(linear2(relu(norm1(linear1 x)))) + (transform x or x))
  Var<T> h = first_.Forward(p, x);
  Var<T> residual = transform_ ? transform_->Forward(p, x) : x;
  return second_.Forward(p, h, residual);
}

Conv1dGn::Conv1dGn(ParameterLayout* layout, const std::string& conv, const std::string& norm,
                   int in, int out, bool relu, int kernel, int stride)
    : Layer(layout, conv), in_(in), kernel_(kernel), stride_(stride), relu_(relu) {
  CHECK(kernel % 2 == 1) << conv << ": odd kernels only";
  weight_ = layout->Add(conv + ".weight", out, in * kernel, Init::kKaimingUniform, in * kernel);
  gamma_ = layout->Add(norm + ".weight", 1, out, Init::kOnes);
  beta_ = layout->Add(norm + ".bias", 1, out, Init::kZeros);
  Finish(layout);
}

int Conv1dGn::OutputSteps(int steps) const {
  return ConvOutputSteps(steps, kernel_, stride_, (kernel_ - 1) / 2);
}

template <typename T>
Var<T> Conv1dGn::Forward(const Parameters<T>& p, const Var<T>& x, int steps,
                         const Var<T>& residual) const {
  CHECK_EQ(x.cols(), in_) << name() << ": input channels";
  Tape<T>* tape = x.tape();
  SumTerms<T> terms;
  terms.Conv(x, p.OnTape(tape, weight_), steps, kernel_, stride_);
  GroupNormOptions options;
  options.rows_per_sample = OutputSteps(steps);
  options.relu = relu_;
  return NormalizedSum(terms, p.OnTape(tape, gamma_), p.OnTape(tape, beta_), options, residual);
}

Res1d::Res1d(ParameterLayout* layout, const std::string& name, int in, int out, int stride)
    : Layer(layout, name),
      conv1_(layout, name + ".conv1", name + ".bn1", in, out, /*relu=*/true, 3, stride),
      conv2_(layout, name + ".conv2", name + ".bn2", out, out, /*relu=*/true, 3, 1) {
  if (stride != 1 || in != out) {
    downsample_.emplace(layout, name + ".downsample.0", name + ".downsample.1", in, out,
                        /*relu=*/false, 1, stride);
  }
  Finish(layout);
}

template <typename T>
Var<T> Res1d::Forward(const Parameters<T>& p, const Var<T>& x, int steps) const {
  // relu(bn2(conv2(relu(bn1(conv1 x)))) + (downsample x or x))
  const int out_steps = OutputSteps(steps);
  Var<T> h = conv1_.Forward(p, x, steps);
  Var<T> residual = downsample_ ? downsample_->Forward(p, x, steps) : x;
  return conv2_.Forward(p, h, out_steps, residual);
}

#define SSLI_INSTANTIATE_BASIC_LAYERS(T)                                                          \
  template Var<T> LinearLayer::Forward(const Parameters<T>&, const Var<T>&) const;                \
  template Var<T> LinearLayer::ForwardRelu(const Parameters<T>&, const Var<T>&) const;            \
  template Var<T> LinearGn::Forward(const Parameters<T>&, const Var<T>&, const Var<T>&) const;    \
  template Var<T> LinearGn::ForwardTerms(const Parameters<T>&, const SumTerms<T>&, const Var<T>&) \
      const;                                                                                      \
  template Var<T> LinearRes::Forward(const Parameters<T>&, const Var<T>&) const;                  \
  template Var<T> Conv1dGn::Forward(const Parameters<T>&, const Var<T>&, int, const Var<T>&)      \
      const;                                                                                      \
  template Var<T> Res1d::Forward(const Parameters<T>&, const Var<T>&, int) const;

SSLI_INSTANTIATE_BASIC_LAYERS(float)
SSLI_INSTANTIATE_BASIC_LAYERS(double)

}  // namespace ssli::nets
