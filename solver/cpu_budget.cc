#include "solver/cpu_budget.h"

#include <sched.h>

#include <algorithm>

namespace ssli::solver {

int AvailableCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

int CapThreads(int requested, std::string* note) {
  const int cpus = AvailableCpus();
  if (requested <= cpus) return requested;
  if (note != nullptr) {
    *note = "threads: " + std::to_string(requested) + " requested, " + std::to_string(cpus) +
            " used (this process may run on " + std::to_string(cpus) +
            " CPUs; more threads would only wait for a core)";
  }
  return cpus;
}

}  // namespace ssli::solver
