#include "study/mpi_job.hpp"

#include <cstdlib>
#include <stdexcept>

#ifdef HPSIM_WITH_MPI
#include <mpi.h>
#endif

namespace hpsim::study_detail {

namespace {

// Open MPI and MPICH (PMI) each set these in the processes mpirun starts.
bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
}

}  // namespace

MpiJob::MpiJob([[maybe_unused]] const std::string& without_mpi_advice) {
  if (!launched_by_mpirun()) return;
#ifdef HPSIM_WITH_MPI
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  joined_ = true;
#else
  throw std::runtime_error("this hpsim was built without MPI" + without_mpi_advice);
#endif
}

MpiJob::~MpiJob() {
#ifdef HPSIM_WITH_MPI
  if (joined_) MPI_Finalize();
#endif
}

void MpiJob::barrier() const {
#ifdef HPSIM_WITH_MPI
  if (joined_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

long MpiJob::sum(long value) const {
#ifdef HPSIM_WITH_MPI
  if (joined_) {
    long total = 0;
    MPI_Allreduce(&value, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    return total;
  }
#endif
  return value;
}

int MpiJob::status_of_rank_zero(int status) const {
#ifdef HPSIM_WITH_MPI
  if (joined_) MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return status;
}

}  // namespace hpsim::study_detail
