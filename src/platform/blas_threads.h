// BLAS stays on the thread that calls it. A threaded BLAS (OpenBLAS, which Debian selects for
// libblas.so.3 once octave or libopenblas0 is installed) may run worker threads beside the flights:
// issue 21 measured one spinning on the other core (3 s of system time in an 8 s sweep at --jobs 1;
// --jobs 2 scaling 1.6-1.8x instead of 1.9x); OpenBLAS 0.3.21 here did not show it. Hummingbird
// calls LAPACK only through Simbody (small matrices, every flight), so one thread loses nothing.
#pragma once

namespace hummingbird {

// For the hummingbird executable, first thing in main(): unless the user set OPENBLAS_NUM_THREADS
// (or FLEXIBLAS_NUM_THREADS), whose choice wins, sets that variable to 1 for the processes the program
// starts, and the threaded BLAS already loaded to one thread through its own setter. (Setting the
// variable earlier does not work: glibc's own initialisation, after .preinit_array, puts back the
// environment the process was started with, and OpenBLAS's constructor reads it then.)
void single_threaded_blas();

// The threads the threaded BLAS in this process runs with (the largest, if there are several), asked
// through its own get entry; 0 when no threaded BLAS is loaded. summary.json records it.
int blas_threads();

// After the fact, for a BLAS already started (Python or Octave, whose main() is not ours): while it
// lives, every threaded BLAS found in the process with dlsym (OpenBLAS, FlexiBLAS, through their own
// get/set entries) runs one thread; the destructor gives each its count back, so the user's own
// matrix work in that process keeps its threads. A sweep holds one.
class SingleThreadedBlas {
 public:
  SingleThreadedBlas();
  ~SingleThreadedBlas();
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;
  int capped() const { return n_; }  // How many libraries were set to one thread.

 private:
  struct Saved {
    void (*set)(int);
    int threads;
  };
  Saved saved_[2] = {};
  int n_ = 0;
};

}  // namespace hummingbird
