// Running a grid on a cluster through MPI (OpenMPI, MPICH, ...): the same
// jobs as runner.hpp spread over the ranks dynamically, with rank 0
// gathering the results and writing the result file.
//
//   if (bfar::eval::launched_by_mpi()) {               // under mpirun / srun
//     bfar::eval::MpiSession mpi;                      // MPI_Init_thread
//     auto outcome = bfar::eval::run_grid_mpi(grid, out / "grid.csv", options, mpi);
//     if (outcome.root) ...                            // rank 0: outcome.rows
//   }
//
// Protocol (MPI_THREAD_FUNNELED: only each process's main thread calls MPI):
//   * rank 0's main thread is the coordinator. It owns the store, resumes
//     from it (plan_grid, with `restart` as in run_grid) and hands out the
//     pending jobs one at a time, in plan order, to whoever asks. It polls
//     for requests with MPI_Iprobe and sleeps 1 ms between polls, so it
//     does not spin a core that a job needs.
//   * a second thread on rank 0 runs jobs from the same queue, so rank 0
//     computes too (with -np N there are N workers);
//   * ranks 1.. loop: send a request (carrying the previous job's result),
//     receive a job index, run it; index -1 means stop.
//   * a result travels as its CSV line (row.hpp: exact round-trip
//     numbers), so rows gathered by rank 0 are bit-identical to the rows a
//     threaded run computes; rank 0 checks that each has the key and
//     fingerprint of the job it handed out, and puts it into the store at once
//     (the file is rewritten atomically, as in run_grid).
// Before any job every rank checks, collectively, that its grid has the same
// jobs and fingerprints as rank 0's and that rank 0 could open and plan its
// store; otherwise every rank throws (no rank is left waiting).
// A job that fails on any rank stops the handing out; the jobs in progress
// finish, every rank leaves the loop, and rank 0 throws the failure ("rank
// R, job J (a = .., b = .. on SEQ): <what>"), the others return normally.
// MPI cannot be initialised twice in a process: one MpiSession per process.
//
// Errors: MpiSession throws bfar::Error when bfar was built without MPI
// (BFAR_WITH_MPI=OFF or MPI not found) or the library gives less than
// MPI_THREAD_FUNNELED; run_grid_mpi throws as run_grid does, ConfigError
// when the ranks' grids differ ("mpi"), and bfar::Error for a malformed
// message.
#pragma once

#include <filesystem>

#include "bfar/eval/grid/job.hpp"
#include "bfar/eval/grid/runner.hpp"

namespace bfar::eval {

/// Whether this library was built with MPI.
bool mpi_compiled() noexcept;

/// Whether an MPI launcher started this process: OpenMPI's mpirun
/// (OMPI_COMM_WORLD_SIZE), a PMIx launcher such as srun (PMIX_RANK), or
/// MPICH's Hydra / PMI-1 (PMI_RANK). Reads the environment only: an ordinary
/// run never initialises MPI.
bool launched_by_mpi() noexcept;

/// MPI_Init_thread(MPI_THREAD_FUNNELED) on construction, MPI_Finalize on
/// destruction (unless MPI was already initialised by someone else).
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const noexcept { return rank_; }
  int size() const noexcept { return size_; }

 private:
  int rank_ = 0, size_ = 1;
  bool owns_ = false;
};

/// Runs the grid's pending jobs on every rank of MPI_COMM_WORLD (collective:
/// every rank calls it with the same grid). `csv` is the result file, opened
/// by rank 0 only; options.threads is ignored (one job at a time per rank,
/// plus rank 0's coordinator); options.progress is called on rank 0 with the
/// scans of every finished job. On rank 0 the outcome has the rows of every
/// job; on the other ranks `root` is false and `rows` is empty.
GridOutcome run_grid_mpi(const Grid& grid, const std::filesystem::path& csv,
                         const GridRunOptions& options, const MpiSession& session);

}  // namespace bfar::eval
