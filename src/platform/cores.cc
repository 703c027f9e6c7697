#include "platform/cores.h"

#include <errno.h>
#include <sched.h>

#include <algorithm>
#include <thread>

namespace hummingbird {

int usable_cores() {
  // A mask sized for the machine's CPUs, grown while the kernel says it is too small (EINVAL:
  // more CPUs than CPU_SETSIZE's 1024).
  for (int cpus = 1024; cpus <= (1 << 20); cpus *= 2) {
    cpu_set_t* set = CPU_ALLOC(cpus);
    if (!set) break;
    const size_t size = CPU_ALLOC_SIZE(cpus);
    CPU_ZERO_S(size, set);
    const int got = sched_getaffinity(0, size, set);
    const int n = got == 0 ? CPU_COUNT_S(size, set) : 0;
    CPU_FREE(set);
    if (got == 0) return std::max(1, n);
    if (errno != EINVAL) break;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace hummingbird
