#include "apps/batch_job.h"

#include <unistd.h>

#include <chrono>
#include <cstdint>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "apps/build_identity.h"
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

#ifndef DMOC_VERSION
#error "DMOC_VERSION must be defined (apps/CMakeLists.txt)"
#endif

namespace apps {
namespace {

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

}  // namespace

std::string JobName(int id) { return fmt::format("{:04d}", id); }

std::string Fnv1a64(const std::string& text) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

nlohmann::json JobKey(const BatchJob& job) {
  return {{"file", job.file},
          {"command", job.command},
          {"overrides", job.overrides},
          {"problem_hash", Fnv1a64(ResolvedProblemText(job))},
          {"dmoc_version", std::string(DMOC_VERSION) + "+" + BuildIdentity()}};
}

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

std::string HostName() {
  char name[256] = {0};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

}  // namespace apps
