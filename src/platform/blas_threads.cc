#include "platform/blas_threads.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>

namespace hummingbird {

namespace {
// Each library's documented C entries: int get(void), void set(int). (BLIS's take a 64-bit dim_t and
// are left out: Debian never selects it on its own.)
const char* const kEntries[][2] = {{"openblas_get_num_threads", "openblas_set_num_threads"},
                                   {"flexiblas_get_num_threads", "flexiblas_set_num_threads"}};
}  // namespace

int blas_threads() {
  int most = 0;
  for (const auto& e : kEntries)
    if (void* get = ::dlsym(RTLD_DEFAULT, e[0])) most = std::max(most, reinterpret_cast<int (*)()>(get)());
  return most;
}

void single_threaded_blas() {
  if (std::getenv("OPENBLAS_NUM_THREADS") || std::getenv("FLEXIBLAS_NUM_THREADS")) return;
  ::setenv("OPENBLAS_NUM_THREADS", "1", 0);
  ::setenv("FLEXIBLAS_NUM_THREADS", "1", 0);
  for (const auto& e : kEntries)
    if (void* set = ::dlsym(RTLD_DEFAULT, e[1])) reinterpret_cast<void (*)(int)>(set)(1);
}

SingleThreadedBlas::SingleThreadedBlas() {
  for (const auto& e : kEntries) {
    void* get = ::dlsym(RTLD_DEFAULT, e[0]);
    void* set = ::dlsym(RTLD_DEFAULT, e[1]);
    if (!get || !set) continue;
    Saved s{reinterpret_cast<void (*)(int)>(set), reinterpret_cast<int (*)()>(get)()};
    if (s.threads <= 1) continue;
    s.set(1);
    saved_[n_++] = s;
  }
}

SingleThreadedBlas::~SingleThreadedBlas() {
  for (int i = 0; i < n_; ++i) saved_[i].set(saved_[i].threads);
}

}  // namespace hummingbird
