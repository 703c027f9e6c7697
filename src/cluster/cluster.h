// The processes of one sweep: a single process, or the ranks of an Open MPI launch (`mpirun -n R`,
// Slurm's `srun`). A thin message layer over MPI with no MPI type in its interface, so the sweep
// command is the same code with or without MPI, and a build without Open MPI still has it (as one
// rank). Only the thread that called init() may call the others (MPI_THREAD_FUNNELED).
#pragma once

#include <string>
#include <vector>

namespace hummingbird {

class Cluster {
 public:
  // Joins the launch when this process was started by mpirun or srun (their environment says so);
  // otherwise, or in a build without MPI, one rank of one. MPI is never initialized for a process
  // that was not launched as a rank: a singleton MPI_Init starts a daemon and costs a second.
  static Cluster& init();
  // MPI_Finalize when it was initialized. Called by the destructor too.
  void finalize();
  ~Cluster();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  bool mpi() const { return initialized_; }  // Launched as a rank (MPI initialized), even of one.
  // "Open MPI 4.1.4" style name of the library, or "" when built without MPI.
  static std::string library();

  // Point to point; returns when the message is handed over (the receiver polls), sleeping meanwhile.
  void send(int to, int tag, const std::string& bytes);
  // A message waiting from anyone, received; false when there is none.
  bool poll(int* from, int* tag, std::string* bytes);
  // bytes on root go to every rank.
  void broadcast(std::string& bytes, int root = 0);
  // Every rank's text, on root (others get an empty list).
  std::vector<std::string> gather(const std::string& text, int root = 0);

 private:
  Cluster() = default;
  int rank_ = 0, size_ = 1;
  bool initialized_ = false;
};

}  // namespace hummingbird
