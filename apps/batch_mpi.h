// dmoc batch on MPI (docs/batches.md): `mpirun -n K dmoc batch MANIFEST --out DIR`.
//
// Rank 0 is the batch as on one machine (it reads the manifest, skips the finished jobs, orders
// the rest largest first, runs jobs on its own --jobs threads and is the only writer of
// results.csv, batch.json and the rows DIR/jobs/<id>.json); ranks 1..K-1 ask it for jobs, run
// them on their --jobs threads into DIR/jobs/<id>/ (DIR on a file system every rank sees) and
// send the row back. A job counts as finished only once rank 0 wrote its row, so a rank killed
// at any moment loses only its running jobs, which the next invocation runs again.
//
// Only the main thread of a rank calls MPI (MPI_THREAD_FUNNELED); waits poll with a short sleep
// instead of MPI's busy wait, so a rank's waiting does not take a core from its solves.
// Without MPI (built with DMOC_MPI=OFF, or not started by an MPI launcher) the world is one rank
// and none of this runs.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/batch_manifest.h"

namespace apps {

// MPI_Init_thread when the process was started by an MPI launcher (mpirun, srun: its
// environment says so) and dmoc was built with MPI; MPI_Finalize on destruction. Otherwise
// nothing: a plain `dmoc batch` never touches MPI. Throws common::InputError when started by a
// launcher with more than one rank in a dmoc built without MPI (each rank would run the whole
// batch into the same directory).
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// This process's rank and the number of ranks: 0 and 1 unless an MpiSession initialised MPI.
int MpiRank();
int MpiSize();

// What rank 0's service needs from the batch; all three are called from the main thread only,
// `next` and `record` must be safe alongside rank 0's own job threads.
struct BatchQueue {
  std::function<const BatchJob*()> next;                       // nullptr: no job left
  std::function<nlohmann::json(const BatchJob&)> key;         // the job's JobKey
  std::function<void(const nlohmann::json& row)> record;      // a remote rank's finished row
};

// Rank 0: tells ranks 1..K-1 to start (code 0) or to return `code` at once (rank 0 failed to
// set up the batch, and reports why itself).
void StartRemoteRanks(int code);

// Rank 0: hands out queue.next() to the ranks asking, records their rows, returns once every
// remote rank has run out of jobs. Aborts the MPI job (MPI_Abort) on an internal error, so no
// rank waits forever.
void ServeRemoteRanks(const BatchQueue& queue);

// Ranks 1..K-1: waits for rank 0's start, then runs the jobs it hands out on `threads` threads
// into jobs_dir/<id>/ until it has none left; returns the exit code (0, or rank 0's setup code).
int RunRemoteRank(const std::string& jobs_dir, int threads);

}  // namespace apps
