#include "solver/gradient_norms.h"

#include <cmath>
#include <set>

#include <glog/logging.h>

namespace ssli::solver {

namespace {

double SquaredNorm(const float* gradient, int64_t offset, int64_t size) {
  double sum = 0;
  for (int64_t i = offset; i < offset + size; ++i) {
    sum += static_cast<double>(gradient[i]) * gradient[i];
  }
  return sum;
}

}  // namespace

double GradientNorm(const float* gradient, int64_t offset, int64_t size) {
  return std::sqrt(SquaredNorm(gradient, offset, size));
}

double SquaredNormAndBlockNorms(const float* gradient, int64_t num_parameters,
                                const std::vector<ParameterBlockRange>& blocks,
                                std::vector<double>* block_norms) {
  block_norms->clear();
  int64_t next = 0;  // blocks tile [0, num_parameters) in order iff `next` ends there
  double total = 0;
  for (const ParameterBlockRange& b : blocks) {
    const double sq = SquaredNorm(gradient, b.offset, b.size);
    block_norms->push_back(std::sqrt(sq));
    total += sq;
    next = (next == b.offset) ? b.offset + b.size : -1;
  }
  return next == num_parameters ? total : SquaredNorm(gradient, 0, num_parameters);
}

void CheckParameterBlocks(const std::vector<ParameterBlockRange>& blocks, int64_t num_parameters) {
  std::set<std::string> names;
  for (const ParameterBlockRange& b : blocks) {
    CHECK(!b.name.empty()) << "parameter block without a name";
    CHECK(names.insert(b.name).second) << "parameter block name repeated: " << b.name;
    CHECK(b.offset >= 0 && b.size >= 0 && b.offset + b.size <= num_parameters)
        << "parameter block " << b.name << " [" << b.offset << ", " << b.offset + b.size
        << ") outside [0, " << num_parameters << ")";
  }
}

std::string ParameterBlocksFingerprint(const std::vector<ParameterBlockRange>& blocks,
                                       int64_t num_parameters) {
  std::string s;
  for (const ParameterBlockRange& b : blocks) {
    if (!s.empty()) s += ",";
    s += b.name + ":" + std::to_string(b.size);
  }
  return s + "|" + std::to_string(num_parameters);
}

}  // namespace ssli::solver
