// sdfdem under an MPI launcher (mpirun, srun): the MPI session of the process and the group of
// ranks its run is shared between (solver/engine/rank_group.h says how the work is shared).
//
// MPI is initialised only when a launcher started the process (core/launcher_processes.h), so
// a plain `sdfdem run` never loads it. Only the thread that runs the step loop calls MPI, one
// call at a time (MPI_THREAD_SERIALIZED: TBB may run the loop's collectives from any of its
// threads, never two at once).
//
// A rank that fails (an error, a signal other than the stop signals) must not leave the others
// waiting in a collective for ever: abortRun() ends every rank of the job (MPI_Abort); Open
// MPI's mpirun also ends the job when one of its processes exits with a non-zero code.
//
// Example (solver/main.cpp):
//   std::optional<MpiSession> mpi = MpiSession::startIfLaunched(argc, argv);
//   RunOptions o;  o.ranks = mpi ? &mpi->world() : &singleProcess();
#pragma once

#include <memory>
#include <optional>

#include "solver/engine/rank_group.h"

namespace sdfdem {

class MpiRankGroup;

class MpiSession {
  public:
    /// Initialises MPI when an MPI launcher started this process; nullopt otherwise.
    static std::optional<MpiSession> startIfLaunched(int& argc, char**& argv);
    MpiSession(MpiSession&&) noexcept;
    MpiSession& operator=(MpiSession&&) noexcept;
    /// MPI_Finalize: every rank must get here (a collective).
    ~MpiSession();

    /// MPI_COMM_WORLD as a RankGroup.
    const RankGroup& world() const;
    /// Ends every rank of the job with `code` (MPI_Abort): for a rank that cannot go on.
    [[noreturn]] void abortRun(int code) const;

  private:
    MpiSession();
    std::unique_ptr<MpiRankGroup> world_;
};

}  // namespace sdfdem
