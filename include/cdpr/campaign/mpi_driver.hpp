#pragma once
//! The MPI driver: rank 0 owns the ResultsStore and hands out one run index at a time to whichever
//! rank asks (dynamic load balancing); it also runs runs itself on a worker thread, so K ranks on
//! K cores keep K cores busy. Only rank 0's main thread calls MPI (MPI_THREAD_FUNNELED).
//! Built only when CMake finds MPI (CDPR_HAVE_MPI); otherwise mpi_available() is false.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "cdpr/campaign/run_row.hpp"

namespace cdpr::campaign::mpi {

bool mpi_available();
//! An MPI launcher's variables are set (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK).
bool launched();

struct Sinks {
  //! Rank 0 only: decides the pending runs once MPI is up (reads the store).
  std::function<std::vector<std::size_t>()> pending;
  //! Rank 0 only, called from one thread at a time: store a finished run.
  std::function<void(const RunResult&, const std::string& worker)> store;
};

struct MpiOutcome {
  int rank = 0, size = 1;
  //! Every rank: the exit code of rank 0's refusal of the campaign (its `pending` threw before
  //! any run: 2 for an InputError, 1 otherwise), 0 when it ran. Rank 0 prints the refusal's line
  //! (`cdpr: …`) on stderr before any rank can stop — mpirun may end the job as soon as one rank
  //! exits, so a line printed later could be lost — and does not rethrow.
  int refusal_exit_code = 0;
};

//! Initialises MPI, runs the campaign over the ranks, finalises. Throws cdpr::Error when MPI is
//! unavailable. An error of rank 0's `pending` (a locked folder, a --resume refusal) is
//! broadcast, so every rank stops cleanly with its exit code; a failure during the runs aborts
//! the job (MPI_Abort, exit 1).
MpiOutcome run(const io::Campaign& campaign, const Sinks& sinks);

}  // namespace cdpr::campaign::mpi
