#include "bin/version.h"

#include "nets/kernels/kernels.h"
#include "ssli_git_commit.h"

namespace ssli {

std::string VersionText() {
  return std::string("ssli ") + SSLI_VERSION + " (git " + SSLI_GIT_COMMIT + ", " + SSLI_BUILD_TYPE +
         " build)\n" + nets::kernels::IsaDescription() + "\n";
}

}  // namespace ssli
