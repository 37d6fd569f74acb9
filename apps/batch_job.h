// One job of dmoc batch (apps/batch_command.cc): its content key, its run, its size for the
// start order. Shared by the one-machine batch, the MPI ranks (apps/batch_mpi.h) and the merge.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "apps/batch_manifest.h"
#include "ocp/thread_budget.h"

namespace apps {

// The job's directory name under DIR/jobs: its id with four digits ("0007").
std::string JobName(int id);

// 64-bit FNV-1a as 16 hex digits: a change detector, not a cryptographic hash.
std::string Fnv1a64(const std::string& text);

// What a finished row must match for the job to be skipped on a re-run: file, command,
// overrides, a hash of the problem as resolved after the overrides, the dmoc version with the
// build identity (apps/build_identity.h).
nlohmann::json JobKey(const BatchJob& job);

// Runs one job into job_dir; never throws (a failing job is a row with status "failed" and its
// message). The row is `key` plus job, status, J, iterations, converged, error, wall_seconds.
nlohmann::json RunOneJob(const BatchJob& job, const nlohmann::json& key,
                         const std::string& job_dir, ocp::ThreadBudget* threads);

// A size measure of a job for the start order (largest first), not a time.
double EstimatedWork(const BatchJob& job);

// This machine's name (gethostname), for a row's `host`.
std::string HostName();

}  // namespace apps
