// Batch manifests (apps/PROBLEM_FORMAT.md, "Batch manifests"): which problem files to run, with
// which overrides. Two forms:
//
//   plain text, one job per line:   problems/pd-2b.yaml --set parameters.m=5 [--command simulate]
//                                   (# starts a comment; quotes '...' or "..." group words)
//   YAML:                           defaults: {command: solve, set: {solver.max_iterations: 50}}
//                                   jobs:
//                                     - problems/pd-2b.yaml
//                                     - {file: problems/pd-2b.yaml, set: {parameters.m: 5}}
//                                     - file: problems/sm-1a.yaml
//                                       grid: {parameters.m1: [1, 2, 3], horizon.tf: [0.5, 1]}
//                                   (or just the list of jobs at the top level)
//
// A `grid` expands into one job per combination (the first key varies slowest); `set` is a map
// path -> value or a list of "path=value". Relative file paths are relative to the manifest's
// directory. Jobs are numbered in expansion order: job ids 1..n are stable as long as the
// manifest is, which is what lets a re-run recognise finished work.
#pragma once

#include <string>
#include <vector>

namespace apps {

struct BatchJob {
  int id = 0;                     // 1-based, in expansion order
  std::string command = "solve";  // "solve" | "simulate"
  std::string file;
  std::vector<std::string> overrides;  // "path=value", applied in order
};

// Throws common::InputError("<manifest>: <path or line>", ...) on a malformed manifest, or one
// that expands to more than 100000 jobs.
std::vector<BatchJob> ReadManifest(const std::string& manifest);

}  // namespace apps
