#pragma once
// The processes of a falsification: one when ecpd was not started by mpirun (or was built
// without Open MPI), otherwise MPI_COMM_WORLD. Runs are dealt to ranks by index (run i to rank
// i mod size); the ranks meet only at barriers, and the results travel through DIR/runs.sqlite,
// so the outcome does not depend on the number of ranks.
#include <string>

namespace ecpd::falsification {

class Distributed {
 public:
  // Initialises MPI when this build has it and the process was started by mpirun (Open MPI's
  // OMPI_COMM_WORLD_SIZE or a PMI/PMIx environment); finalises it on destruction.
  Distributed();
  ~Distributed();
  Distributed(const Distributed&) = delete;
  Distributed& operator=(const Distributed&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  void barrier() const;
  // The logical OR of `flag` over the ranks (a rank that failed tells the others).
  bool any(bool flag) const;
  static bool built();  // this ecpd was built with MPI

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

}  // namespace ecpd::falsification
