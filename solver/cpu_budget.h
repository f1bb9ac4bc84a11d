// How many threads a command may usefully run: the CPUs this process may
// use (sched_getaffinity: a Slurm allocation, taskset or a container's
// cpuset, not the machine's core count). A thread beyond that only waits
// for a core, and with threads that meet at every pass the whole step then
// waits for the slowest; hundreds of them make no progress at all. So a
// requested count is capped at the available CPUs (the run says so), and
// counts above kMaxThreads are refused as `--threads` is elsewhere.
//
//   std::string note;
//   const int threads = CapThreads(requested, &note);   // 2 on a 2-CPU machine
//   if (!note.empty()) std::cout << note << "\n";
#pragma once

#include <string>

namespace ssli::solver {

inline constexpr int kMaxThreads = 256;

// CPUs this process may run on (>= 1).
int AvailableCpus();

// min(requested, AvailableCpus()); `note` (optional) says so when capped.
int CapThreads(int requested, std::string* note);

}  // namespace ssli::solver
