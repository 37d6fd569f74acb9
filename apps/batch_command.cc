// dmoc batch MANIFEST --jobs N --out DIR: many solves on N threads, resumable.
//
// Layout of DIR:
//   DIR/jobs/<id>/       outputs of job <id> (summary.json, trajectory.csv)
//   DIR/jobs/<id>.json   the job's result row; written atomically as the job's last act, so it
//                        exists exactly when the job is finished (ok or failed)
//   DIR/results.csv      one row per finished job, rewritten atomically (temporary + rename)
//                        at the start and after every finished job, before that job's row: so
//                        at any moment, a kill included, it lists every job that has a row
// A re-run skips the jobs whose row exists, did not fail, and matches the manifest's job by
// content (JobKey: file, command, overrides, a hash of the problem as resolved after the
// overrides, the dmoc version): a batch killed half-way resumes where it stopped, a job whose
// problem file changed runs again, and no job is listed twice. A failed job (status "failed":
// the file did not load, an integration or the optimiser failed, an output could not be
// written) is retried on every re-run; "not_converged" is a result and is kept.
// Jobs start largest first (EstimatedWork), so that the longest one does not start last and
// leave the other threads idle at the end (longest-processing-time scheduling); results.csv
// stays in manifest order. A job that finds a thread idle (the others have run out of jobs)
// borrows it for its Gauss-Newton model's backward solves (ocp/thread_budget.h).
#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "apps/batch_manifest.h"
#include "apps/commands.h"
#include "apps/design_file.h"
#include "apps/loaded_problem.h"
#include "apps/outputs.h"
#include "apps/overrides.h"
#include "apps/problem_file.h"
#include "apps/repeat_expansion.h"
#include "apps/run_outputs.h"
#include "apps/solve_core.h"
#include "common/input_error.h"
#include "ocp/thread_budget.h"

namespace apps {
namespace {

std::string JobName(int id) { return fmt::format("{:04d}", id); }

#ifndef DMOC_VERSION
#error "DMOC_VERSION must be defined (apps/CMakeLists.txt)"
#endif

// 64-bit FNV-1a: a change detector for the resolved problem, not a cryptographic hash.
std::string Fnv1a64(const std::string& text) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

// The problem file as the job runs it: loaded, overridden and emitted again, so that a change
// of any value (in the file or in what it is given) changes the text, and a change of comments
// or layout does not. A file that does not load is keyed by its error (the job will fail).
std::string ResolvedProblemText(const BatchJob& job) {
  try {
    // Resolved as the reader resolves it (repeats expanded, overrides of generated entries; a
    // design file has no repeats: its overrides applied).
    YAML::Node root = LoadYamlFile(job.file);
    if (IsDesignFile(job.file)) {
      for (const std::string& o : job.overrides) ApplyOverride(root, o, job.file);
    } else {
      root = ResolveProblemTree(root, job.file, job.overrides).tree;
    }
    YAML::Emitter e;
    e << root;
    return e.c_str();
  } catch (const std::exception& e) {
    return std::string("error: ") + e.what();
  }
}

// What a finished row must match for the job to be skipped on a re-run.
nlohmann::json JobKey(const BatchJob& job) {
  return {{"file", job.file},
          {"command", job.command},
          {"overrides", job.overrides},
          {"problem_hash", Fnv1a64(ResolvedProblemText(job))},
          {"dmoc_version", DMOC_VERSION}};
}

// A design file's job (command solve): dmoc design into job_dir with the default minimiser;
// J is the design cost. Throws common::InputError on bad input.
void RunDesignJob(const BatchJob& job, const std::string& job_dir, nlohmann::json* row) {
  if (job.command != "solve")
    throw common::InputError(job.file, "a design file runs as 'solve' (dmoc design), not '" +
                                           job.command + "'");
  DesignRunOptions o;
  o.file = job.file;
  o.overrides = job.overrides;
  o.out = job_dir;
  o.quiet = true;
  const int exit_code = RunDesign(o);
  if (::access((job_dir + "/summary.json").c_str(), R_OK) != 0)
    throw std::runtime_error(fmt::format("the design run failed (exit {})", exit_code));
  const nlohmann::json s = nlohmann::json::parse(ReadWholeFile(job_dir + "/summary.json"));
  (*row)["J"] = s["cost"];
  (*row)["iterations"] = s["iterations"];
  (*row)["converged"] = s["converged"];
  (*row)["status"] = s["converged"].get<bool>() ? "ok" : "not_converged";
  if (!s["converged"].get<bool>()) (*row)["error"] = s["stop_reason"];
}

// Runs one job; never throws (a failing job is a row with its message).
nlohmann::json RunOneJob(const BatchJob& job, const nlohmann::json& key,
                         const std::string& job_dir, ocp::ThreadBudget* threads) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json row = key;
  row["job"] = job.id;
  row["status"] = "failed";
  row["J"] = nullptr;
  row["iterations"] = nullptr;
  row["converged"] = false;
  row["error"] = "";
  try {
    if (IsDesignFile(job.file)) {
      RunDesignJob(job, job_dir, &row);
      row["wall_seconds"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return row;
    }
    const LoadedProblem p = LoadProblem(job.file, job.overrides);
    SimulationResult sim;
    RunInfo info;
    std::string error;
    if (job.command == "simulate") {
      sim = Simulate(p, *InitialGuessControl(p));
      info.command = "simulate";
      info.converged = sim.ok;
      info.stop_reason = "SIMULATION";
      info.forward_solves = 1;
      info.wall_seconds = sim.wall_seconds;
      if (!sim.ok) error = "integration failed: " + sim.message;
    } else {
      SolveOutcome out = SolveLoaded(p, false, threads);
      sim = out.simulation;
      info = out.info;
      error = out.error;
    }
    if (error.empty()) {
      WriteRunOutputs(job_dir, p, sim, info, FigureOptions{});
      row["J"] = sim.cost;
      row["iterations"] = info.iterations;
      row["converged"] = info.converged;
      row["status"] = info.converged ? "ok" : "not_converged";
      if (!info.converged) row["error"] = info.stop_reason + ": " + info.message;
    } else {
      row["error"] = error;
    }
  } catch (const std::exception& e) {
    row["error"] = e.what();
  }
  row["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

// RFC 4180 quoting where needed.
std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string ResultsCsv(const std::map<int, nlohmann::json>& rows) {
  std::string out = "job,file,command,overrides,status,J,iterations,wall_seconds,error\n";
  for (const auto& [id, r] : rows) {
    std::string overrides;
    for (const auto& o : r["overrides"]) overrides += (overrides.empty() ? "" : " ") + o.get<std::string>();
    const auto number = [](const nlohmann::json& v) {
      return v.is_null() ? std::string() : fmt::format("{}", v.get<double>());
    };
    out += fmt::format("{},{},{},{},{},{},{},{:.3f},{}\n", id,
                       CsvCell(r["file"].get<std::string>()),
                       CsvCell(r["command"].get<std::string>()), CsvCell(overrides),
                       r["status"].get<std::string>(), number(r["J"]),
                       r["iterations"].is_null() ? "" : std::to_string(r["iterations"].get<int>()),
                       r["wall_seconds"].get<double>(), CsvCell(r["error"].get<std::string>()));
  }
  return out;
}

// The row of a finished job that a re-run keeps: one for this very job (`key`) that did not fail.
bool ReadFinishedRow(const std::string& path, const nlohmann::json& key, nlohmann::json* row) {
  if (::access(path.c_str(), R_OK) != 0) return false;
  try {
    *row = nlohmann::json::parse(ReadWholeFile(path));
    for (auto it = key.begin(); it != key.end(); ++it) {
      if (!row->contains(it.key()) || (*row)[it.key()] != it.value()) return false;
    }
    return row->contains("status") && row->contains("wall_seconds") &&
           (*row)["status"] != "failed";
  } catch (const std::exception&) {
    return false;  // unreadable: run the job again
  }
}

// Temporary files a killed run left behind (".<name>.tmp.XXXXXX", outputs.h) in `dir`.
void RemoveStaleTemporaries(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  std::vector<std::string> stale;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos) {
      stale.push_back(dir + "/" + name);
    }
  }
  ::closedir(d);
  for (const std::string& f : stale) ::unlink(f.c_str());
}

// A size measure of a job for the start order, not a time: the work of a solve grows with the
// model (coordinates + multipliers) times the control coefficients (more parameters, more
// terminal residuals, more iterations); a simulation is one integration. Files that do not load
// get 0: they fail at once when run.
double EstimatedWork(const BatchJob& job) {
  try {
    const LoadedProblem p = LoadProblem(job.file, job.overrides);
    const double size = p.model->nq() + p.model->nlambda();
    if (job.command == "simulate") return size;
    return size * p.problem.MakeParameterization().num_parameters();
  } catch (const std::exception&) {
    return 0.0;
  }
}

std::string Duration(double seconds) {
  if (seconds < 60) return fmt::format("{:.1f} s", seconds);
  if (seconds < 3600) return fmt::format("{}m{:02d}s", int(seconds) / 60, int(seconds) % 60);
  return fmt::format("{}h{:02d}m", int(seconds) / 3600, (int(seconds) % 3600) / 60);
}

}  // namespace

int RunBatch(const BatchOptions& options) {
  const std::vector<BatchJob> jobs = ReadManifest(options.manifest);
  if (options.jobs < 1) throw common::InputError("--jobs", "must be at least 1");
  if (options.out.empty()) throw common::InputError("--out", "an output directory is required");
  const std::string jobs_dir = options.out + "/jobs";
  PrepareOutputDirectory(jobs_dir);

  std::map<int, nlohmann::json> rows;
  std::map<int, nlohmann::json> keys;
  std::vector<const BatchJob*> todo;
  for (const BatchJob& job : jobs) {
    nlohmann::json row;
    keys[job.id] = JobKey(job);
    if (ReadFinishedRow(jobs_dir + "/" + JobName(job.id) + ".json", keys[job.id], &row)) {
      rows[job.id] = row;
    } else {
      todo.push_back(&job);
      RemoveStaleTemporaries(jobs_dir + "/" + JobName(job.id));
    }
  }
  RemoveStaleTemporaries(jobs_dir);
  RemoveStaleTemporaries(options.out);
  // The rows of a previous run that no longer match (stale, failed) leave results.csv now.
  WriteFileAtomically(options.out + "/results.csv", ResultsCsv(rows));
  {
    std::map<const BatchJob*, double> work;
    for (const BatchJob* job : todo) work[job] = EstimatedWork(*job);
    std::stable_sort(todo.begin(), todo.end(), [&](const BatchJob* a, const BatchJob* b) {
      return work[a] > work[b];
    });
  }
  const size_t total = jobs.size(), skipped = rows.size();
  int failed_before = 0;
  for (const auto& entry : rows) failed_before += entry.second["status"] != "ok";
  fmt::print("batch {}: {} jobs on {} threads{}\n", options.manifest, total, options.jobs,
             skipped ? fmt::format(", {} already finished (skipped)", skipped) : "");
  std::fflush(stdout);

  std::mutex mutex;
  std::atomic<size_t> next{0};
  size_t done_now = 0;
  int failed = failed_before;
  const auto start = std::chrono::steady_clock::now();
  const bool tty = ::isatty(STDERR_FILENO);
  // Each worker holds a thread of the budget while it runs; one that has run out of jobs
  // returns it, and a job still running borrows it for its Gauss-Newton rows.
  ocp::ThreadBudget budget(options.jobs);
  auto worker = [&]() {
    const ocp::ThreadBudget::Lease own(&budget);
    for (;;) {
      const size_t k = next++;
      if (k >= todo.size()) return;
      const BatchJob& job = *todo[k];
      const std::string name = JobName(job.id);
      const nlohmann::json row = RunOneJob(job, keys.at(job.id), jobs_dir + "/" + name, &budget);
      std::lock_guard<std::mutex> lock(mutex);
      rows[job.id] = row;
      // results.csv first: a kill between the two writes leaves a job listed whose row is
      // missing (it runs again next time), never a row that results.csv does not list.
      try {
        WriteFileAtomically(options.out + "/results.csv", ResultsCsv(rows));
        WriteFileAtomically(jobs_dir + "/" + name + ".json", row.dump() + "\n");
      } catch (const common::InputError& e) {
        fmt::print(stderr, "\nerror: {}\n", e.what());  // the job will run again next time
      }
      ++done_now;
      if (row["status"] != "ok") {
        ++failed;
        fmt::print(stderr, "{}job {} ({}) {}: {}\n", tty ? "\r\033[K" : "", job.id, job.file,
                   row["status"].get<std::string>(), row["error"].get<std::string>());
      }
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double left = elapsed / done_now * (todo.size() - done_now);
      fmt::print(stderr, "{}batch: {}/{} done, {} failed, elapsed {}, about {} left{}",
                 tty ? "\r\033[K" : "", skipped + done_now, total, failed, Duration(elapsed),
                 Duration(left), tty ? "" : "\n");
      std::fflush(stderr);
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min<int>(options.jobs, std::max<size_t>(1, todo.size()));
  for (int i = 0; i < n; ++i) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (tty && !todo.empty()) fmt::print(stderr, "\n");

  WriteFileAtomically(options.out + "/results.csv", ResultsCsv(rows));
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("batch: {} jobs, {} ok, {} failed ({} run now in {}); results in {}/results.csv\n",
             total, total - failed, failed, todo.size(), Duration(elapsed), options.out);
  return failed == 0 ? kExitOk : kExitNumericalFailure;
}

}  // namespace apps
