// How many cores this process may run on: the default of `sweep --jobs` and of the gnuplots that
// share a run's or a sweep's pictures.
#pragma once

namespace hummingbird {

// The CPUs in this thread's affinity mask (taskset, cgroup cpusets, a batch system's allotment),
// at least 1. std::thread::hardware_concurrency() counts the machine's, so under `taskset -c 0` on
// two cores it said 2, and two flights or two gnuplots took turns on the one core allowed. Falls
// back to the machine's count when the mask cannot be read.
int usable_cores();

}  // namespace hummingbird
