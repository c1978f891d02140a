// The MPI job that `hpsim batch` and `hpsim optimize` run in when mpirun started them: one
// rank (0 of 1) otherwise. Internal to study/; hides whether this hpsim was built with MPI.
#pragma once

#include <string>

namespace hpsim::study_detail {

class MpiJob {
 public:
  // Joins the job when mpirun launched this process. Throws std::runtime_error ("this hpsim
  // was built without MPI" and `without_mpi_advice`) when it did and MPI is not built in.
  explicit MpiJob(const std::string& without_mpi_advice);
  // Leaves the job (MPI_Finalize).
  ~MpiJob();
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Waits for every rank.
  void barrier() const;
  // The sum of every rank's `value`.
  long sum(long value) const;
  // Rank 0's `status`, on every rank: the exit status that rank decided.
  int status_of_rank_zero(int status) const;

 private:
  bool joined_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace hpsim::study_detail
