#include "falsification/distributed.h"

#include <cstdlib>

#ifdef ECPD_HAVE_MPI
#include <mpi.h>
#endif

// Ipopt's sequential MUMPS (libdmumps_seq) exports stand-ins named MPI_Init, MPI_Comm_rank and
// MPI_Finalize that shadow Open MPI's in the same process (measured: MPI_Init resolved to
// libdmumps_seq, then MPI_Comm_size aborted, "called before MPI_INIT"). The profiling names
// PMPI_* are Open MPI's alone, so every call goes through them.

namespace ecpd::falsification {

Distributed::Distributed() {
#ifdef ECPD_HAVE_MPI
  const bool launched =
      std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
  if (!launched) return;
  int already = 0;
  PMPI_Initialized(&already);
  if (!already) {
    PMPI_Init(nullptr, nullptr);
    initialised_ = true;
  }
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

Distributed::~Distributed() {
#ifdef ECPD_HAVE_MPI
  if (initialised_) PMPI_Finalize();
#endif
}

void Distributed::barrier() const {
#ifdef ECPD_HAVE_MPI
  if (size_ > 1) PMPI_Barrier(MPI_COMM_WORLD);
#endif
}

bool Distributed::any(bool flag) const {
#ifdef ECPD_HAVE_MPI
  if (size_ > 1) {
    int in = flag ? 1 : 0, out = 0;
    PMPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out != 0;
  }
#endif
  return flag;
}

bool Distributed::built() {
#ifdef ECPD_HAVE_MPI
  return true;
#else
  return false;
#endif
}

}  // namespace ecpd::falsification
