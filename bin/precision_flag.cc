#include "bin/precision_flag.h"

#include "bin/common_flags.h"
#include "nets/precision.h"

namespace ssli {

bool ApplyPrecisionFlag(std::string* error) {
  nets::Precision precision;
  if (!nets::ParsePrecision(FLAGS_precision, &precision, error) ||
      !nets::UsePrecision(precision, error)) {
    *error = "--precision=" + FLAGS_precision + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace ssli
