// Mechanism design (docs/mechanism-design.md) on a design file, shared by `dmoc design`,
// `dmoc check` on design files and the Python module: the solve, its summary.json and
// analyses.csv in memory, and writing them.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "apps/design_file.h"
#include "apps/plot.h"
#include "optim/constrained_minimizer.h"
#include "design/design_evaluation.h"
#include "design/design_problem.h"

namespace apps {

struct DesignOutcome {
  bool ok = false;     // the minimiser returned a design (converged or not)
  std::string error;   // when !ok: its stop reason
  optim::MinimizerSummary summary;
  nlohmann::json json;       // summary.json
  std::string analyses_csv;  // analyses.csv: the final design's analyses over the input grid
  Eigen::VectorXd q0;        // the final design's coordinates at the first grid point (plots)
};

// Minimises with `method` (gradient_projection | ipopt). Throws common::InputError for an
// unknown method or IPOPT missing from the build.
DesignOutcome SolveDesign(const design::DesignProblem& p, const std::string& file,
                          const std::string& method, int max_iterations);

// analyses.csv of an evaluated design: alpha, coordinates, velocities, accelerations,
// multipliers, the points' positions, the grid-point functionals; %.17g.
std::string AnalysesCsv(const design::DesignProblem& p, const design::DesignEvaluation& e);

// Writes summary.json and analyses.csv (atomically) and with plot the design figures into dir;
// returns the files written.
std::vector<std::string> WriteDesignOutputs(const std::string& dir, const design::DesignProblem& p,
                                            const DesignFileExtras& extras,
                                            const DesignOutcome& outcome, bool plot,
                                            ImageFormat format);

// dmoc check on a design file's problem: the report on out; kExitNumericalFailure when the
// gradient check (with gradient) fails.
int DesignCheck(const design::DesignProblem& p, const std::string& file, bool gradient,
                std::FILE* out);

}  // namespace apps
