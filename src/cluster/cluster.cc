#include "cluster/cluster.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#ifdef HB_WITH_MPI
#include <mpi.h>
#endif

namespace hummingbird {

namespace {
// Set by mpirun (Open MPI), by PMIx launchers (srun --mpi=pmix) and by PMI-1/2 launchers (srun).
bool launched_as_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}
#ifdef HB_WITH_MPI
void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// Every wait in this file: Open MPI's blocking calls (MPI_Send of a large message, MPI_Bcast,
// MPI_Gather, the barrier inside MPI_Finalize) poll on their core until the other side arrives,
// which takes a core from this machine's flights while a rank waits for the slowest. Here the
// request is tested, then slept on, the sleeps growing from 50 us to 10 ms: an idle rank wakes at
// most 100 times a second, well under 1 % of a core (tests/mpi_idle_test.sh), and a message that
// arrives at once is seen within microseconds.
void wait_sleeping(MPI_Request* request, const char* what) {
  auto nap = std::chrono::microseconds(50);
  for (int done = 0;;) {
    check(MPI_Test(request, &done, MPI_STATUS_IGNORE), what);
    if (done) return;
    std::this_thread::sleep_for(nap);
    nap = std::min(nap * 2, std::chrono::microseconds(10000));
  }
}
#endif
}  // namespace

Cluster& Cluster::init() {
  static Cluster cluster;
#ifdef HB_WITH_MPI
  if (!cluster.initialized_ && launched_as_rank()) {
#ifdef OPEN_MPI
    // Open MPI's own choice of messaging layer first probes the cm layer's transports: 0.2 s of
    // MPI_Init on a machine without them, on every rank of every sweep. A sweep sends a few hundred
    // bytes per flight, which the ob1 layer carries as well (shared memory, TCP, InfiniBand through
    // its transports). A choice of the user's (OMPI_MCA_pml, which mpirun --mca pml also sets) stands.
    ::setenv("OMPI_MCA_pml", "ob1", 0);
#endif
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    cluster.initialized_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &cluster.rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &cluster.size_);
  }
#else
  (void)launched_as_rank;
#endif
  return cluster;
}

void Cluster::finalize() {
#ifdef HB_WITH_MPI
  if (initialized_) {
    initialized_ = false;
    // Arrive together first, sleeping (MPI_Finalize's own barrier would poll a core while the
    // slowest rank finishes its flights). Best effort: finalize goes on if the barrier fails.
    MPI_Request request;
    if (MPI_Ibarrier(MPI_COMM_WORLD, &request) == MPI_SUCCESS) {
      try {
        wait_sleeping(&request, "MPI_Ibarrier");
      } catch (const std::runtime_error&) {
      }
    }
    MPI_Finalize();
  }
#endif
}

Cluster::~Cluster() { finalize(); }

std::string Cluster::library() {
#ifdef HB_WITH_MPI
  char version[MPI_MAX_LIBRARY_VERSION_STRING];
  int n = 0;
  MPI_Get_library_version(version, &n);
  std::string s(version, static_cast<size_t>(n));
  const size_t comma = s.find(',');
  return comma == std::string::npos ? s : s.substr(0, comma);
#else
  return "";
#endif
}

void Cluster::send(int to, int tag, const std::string& bytes) {
#ifdef HB_WITH_MPI
  if (bytes.size() > static_cast<size_t>(INT32_MAX)) throw std::runtime_error("MPI: message over 2 GiB");
  MPI_Request request;
  check(MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD, &request),
        "MPI_Isend");
  wait_sleeping(&request, "MPI_Isend");
#else
  (void)to, (void)tag, (void)bytes;
  throw std::logic_error("Cluster::send without MPI");
#endif
}

bool Cluster::poll(int* from, int* tag, std::string* bytes) {
#ifdef HB_WITH_MPI
  if (!initialized_) return false;
  int flag = 0;
  MPI_Status status;
  check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
  if (!flag) return false;
  int n = 0;
  MPI_Get_count(&status, MPI_CHAR, &n);
  bytes->assign(static_cast<size_t>(n), '\0');
  check(MPI_Recv(bytes->data(), n, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  *from = status.MPI_SOURCE;
  *tag = status.MPI_TAG;
  return true;
#else
  (void)from, (void)tag, (void)bytes;
  return false;
#endif
}

void Cluster::broadcast(std::string& bytes, int root) {
#ifdef HB_WITH_MPI
  if (!initialized_) return;
  long long n = static_cast<long long>(bytes.size());
  MPI_Request request;
  check(MPI_Ibcast(&n, 1, MPI_LONG_LONG, root, MPI_COMM_WORLD, &request), "MPI_Ibcast");
  wait_sleeping(&request, "MPI_Ibcast");
  if (n > INT32_MAX) throw std::runtime_error("MPI: broadcast over 2 GiB");
  bytes.resize(static_cast<size_t>(n));
  check(MPI_Ibcast(bytes.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD, &request), "MPI_Ibcast");
  wait_sleeping(&request, "MPI_Ibcast");
#else
  (void)bytes, (void)root;
#endif
}

std::vector<std::string> Cluster::gather(const std::string& text, int root) {
#ifdef HB_WITH_MPI
  if (initialized_) {
    const int n = static_cast<int>(text.size());
    std::vector<int> sizes(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
    MPI_Request request;
    check(MPI_Igather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, root, MPI_COMM_WORLD, &request), "MPI_Igather");
    wait_sleeping(&request, "MPI_Igather");
    std::string all;
    if (rank_ == root) {
      long total = 0;
      for (int r = 0; r < size_; ++r) {
        offsets[r] = static_cast<int>(total);
        total += sizes[r];
      }
      all.resize(static_cast<size_t>(total));
    }
    check(MPI_Igatherv(text.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, root,
                       MPI_COMM_WORLD, &request),
          "MPI_Igatherv");
    wait_sleeping(&request, "MPI_Igatherv");
    std::vector<std::string> out;
    if (rank_ == root)
      for (int r = 0; r < size_; ++r) out.push_back(all.substr(offsets[r], sizes[r]));
    return out;
  }
#endif
  (void)root;
  return {text};
}

}  // namespace hummingbird
