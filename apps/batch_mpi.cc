#include "apps/batch_mpi.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#ifdef DMOC_HAVE_MPI
// The C API only: mpi.h would bring the deprecated C++ bindings (a library dmoc does not link).
// Every call goes to the PMPI_ name (MPI's profiling interface, the same functions): the
// sequential MUMPS that IPOPT links defines dummy MPI_Init, MPI_Comm_rank and MPI_Finalize, and
// whichever library loads first would answer an MPI_ call (rank 0 on every rank).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

#include "apps/batch_job.h"
#include "common/input_error.h"
#include "ocp/thread_budget.h"

namespace apps {
namespace {

int g_rank = 0;
int g_size = 1;
bool g_initialised = false;

// Started by an MPI launcher: OpenMPI's mpirun sets OMPI_COMM_WORLD_SIZE, PMIx launchers
// (srun --mpi=pmix, prterun) PMIX_RANK, MPICH's hydra and srun --mpi=pmi2 PMI_RANK.
bool LaunchedByMpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK");
}

enum Tag : int { kStart = 1, kRequest, kJob, kResult, kDone };

// MPI's own waits spin on a core; a rank's waits are rare next to its jobs, so they poll with
// sleeps growing from 50 us to 2 ms: a message is answered within about 2 ms, and rank 0's
// service, which waits the whole batch, wakes at most ~500 times a second.
template <class Done>
void PollUntil(Done done) {
  auto pause = std::chrono::microseconds(50);
  while (!done()) {
    std::this_thread::sleep_for(pause);
    pause = std::min(2 * pause, std::chrono::microseconds(2000));
  }
}

#ifdef DMOC_HAVE_MPI
void SendText(const std::string& text, int to, int tag) {
  MPI_Request request;
  PMPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD,
             &request);
  PollUntil([&] {
    int done = 0;
    PMPI_Test(&request, &done, MPI_STATUS_IGNORE);
    return done != 0;
  });
}

// The next message from `from` with `tag` (MPI_ANY_SOURCE, MPI_ANY_TAG allowed); *status says
// whose and which.
std::string ReceiveText(int from, int tag, MPI_Status* status) {
  PollUntil([&] {
    int ready = 0;
    PMPI_Iprobe(from, tag, MPI_COMM_WORLD, &ready, status);
    return ready != 0;
  });
  int size = 0;
  PMPI_Get_count(status, MPI_CHAR, &size);
  std::string text(static_cast<size_t>(size), '\0');
  PMPI_Recv(text.data(), size, MPI_CHAR, status->MPI_SOURCE, status->MPI_TAG, MPI_COMM_WORLD,
            MPI_STATUS_IGNORE);
  return text;
}

[[noreturn]] void AbortAll(const std::string& what) {
  std::fprintf(stderr, "error: rank %d: %s\n", g_rank, what.c_str());
  std::fflush(stderr);
  PMPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();
}
#else
// A dmoc without MPI has one rank: nothing calls these.
struct MPI_Status {
  int MPI_SOURCE = 0;
  int MPI_TAG = 0;
};
constexpr int MPI_ANY_SOURCE = -1;
constexpr int MPI_ANY_TAG = -1;
void SendText(const std::string&, int, int) { throw std::logic_error("no MPI in this dmoc"); }
std::string ReceiveText(int, int, MPI_Status*) { throw std::logic_error("no MPI in this dmoc"); }
[[noreturn]] void AbortAll(const std::string& what) {
  std::fprintf(stderr, "error: %s\n", what.c_str());
  std::abort();
}
#endif

// A job as rank 0 sends it: the job and its key, so that a remote rank needs neither the
// manifest nor to resolve the problem again.
std::string JobMessage(const BatchJob& job, const nlohmann::json& key) {
  return nlohmann::json{{"id", job.id},
                        {"file", job.file},
                        {"command", job.command},
                        {"overrides", job.overrides},
                        {"key", key}}
      .dump();
}

// A rank > 0: its main thread talks to rank 0 and keeps `threads` workers busy.
class RemoteRank {
 public:
  RemoteRank(std::string jobs_dir, int threads)
      : jobs_dir_(std::move(jobs_dir)), threads_(threads), budget_(threads), host_(HostName()) {}

  void Run() {
    std::vector<std::thread> workers;
    for (int i = 0; i < threads_; ++i) workers.emplace_back([this] { Work(); });
    int outstanding = 0;  // handed out to this rank, row not yet sent back
    bool no_more = false;
    for (;;) {
      while (!no_more && outstanding < threads_) {
        SendText("", 0, kRequest);
        MPI_Status status;
        const std::string reply = ReceiveText(0, kJob, &status);
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (reply.empty()) {
            no_more = no_more_ = true;
          } else {
            assigned_.push_back(nlohmann::json::parse(reply));
            ++outstanding;
          }
        }
        assigned_cv_.notify_all();
      }
      if (outstanding == 0) break;
      std::deque<nlohmann::json> rows;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        finished_cv_.wait(lock, [this] { return !finished_.empty(); });
        rows.swap(finished_);
      }
      for (const nlohmann::json& row : rows) {
        SendText(row.dump(), 0, kResult);
        --outstanding;
      }
    }
    for (std::thread& t : workers) t.join();
    SendText("", 0, kDone);
  }

 private:
  // Holds a thread of the budget while jobs may come; once none will, it returns it, and a job
  // still running borrows it (as on one machine).
  void Work() {
    const ocp::ThreadBudget::Lease own(&budget_);
    for (;;) {
      nlohmann::json message;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        assigned_cv_.wait(lock, [this] { return !assigned_.empty() || no_more_; });
        if (assigned_.empty()) return;
        message = std::move(assigned_.front());
        assigned_.pop_front();
      }
      BatchJob job;
      job.id = message.at("id").get<int>();
      job.file = message.at("file").get<std::string>();
      job.command = message.at("command").get<std::string>();
      job.overrides = message.at("overrides").get<std::vector<std::string>>();
      nlohmann::json row = RunOneJob(job, message.at("key"), jobs_dir_ + "/" + JobName(job.id),
                                     &budget_);
      row["host"] = host_;
      row["rank"] = g_rank;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        finished_.push_back(std::move(row));
      }
      finished_cv_.notify_one();
    }
  }

  const std::string jobs_dir_;
  const int threads_;
  ocp::ThreadBudget budget_;
  const std::string host_;
  std::mutex mutex_;
  std::condition_variable assigned_cv_, finished_cv_;
  std::deque<nlohmann::json> assigned_, finished_;
  bool no_more_ = false;
};

}  // namespace

MpiSession::MpiSession() {
  if (!LaunchedByMpi()) return;
#ifdef DMOC_HAVE_MPI
  int provided = 0;
  PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  g_initialised = true;
  PMPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  PMPI_Comm_size(MPI_COMM_WORLD, &g_size);
  if (provided < MPI_THREAD_FUNNELED) AbortAll("the MPI library does not support threads");
#else
  // The number of ranks the launcher says it started.
  int size = 1;
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(name)) size = std::max(size, std::atoi(v));
  }
  if (size > 1) {
    throw common::InputError("mpirun", "this dmoc was built without MPI (DMOC_MPI=OFF or no "
                                       "libopenmpi-dev): each rank would run the whole batch");
  }
#endif
}

MpiSession::~MpiSession() {
#ifdef DMOC_HAVE_MPI
  if (g_initialised) PMPI_Finalize();
#endif
}

int MpiRank() { return g_rank; }
int MpiSize() { return g_size; }

void StartRemoteRanks(int code) {
  for (int r = 1; r < g_size; ++r) SendText(std::to_string(code), r, kStart);
}

void ServeRemoteRanks(const BatchQueue& queue) {
  try {
    int running = g_size - 1;  // remote ranks that have not said they are done
    while (running > 0) {
      MPI_Status status;
      const std::string text = ReceiveText(MPI_ANY_SOURCE, MPI_ANY_TAG, &status);
      if (status.MPI_TAG == kRequest) {
        const BatchJob* job = queue.next();
        SendText(job ? JobMessage(*job, queue.key(*job)) : std::string(), status.MPI_SOURCE, kJob);
      } else if (status.MPI_TAG == kResult) {
        queue.record(nlohmann::json::parse(text));
      } else if (status.MPI_TAG == kDone) {
        --running;
      } else {
        throw std::logic_error("unexpected message tag " + std::to_string(status.MPI_TAG));
      }
    }
  } catch (const std::exception& e) {
    AbortAll(std::string("batch service: ") + e.what());
  }
}

int RunRemoteRank(const std::string& jobs_dir, int threads) {
  MPI_Status status;
  const int code = std::stoi(ReceiveText(0, kStart, &status));
  if (code != 0) return code;
  try {
    RemoteRank(jobs_dir, threads).Run();
  } catch (const std::exception& e) {
    AbortAll(e.what());
  }
  return 0;
}

}  // namespace apps
