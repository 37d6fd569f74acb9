// A problem file read, built and validated: the spec, the model and the ocp::Problem, plus the
// forward simulation every command shares (simulate, the final pass of solve, batch jobs).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "apps/problem_spec.h"
#include "dae/control_function.h"
#include "dae/descriptor_model.h"
#include "dae/forward_integrator.h"
#include "dae/trajectory.h"
#include "ocp/problem/cost_control.h"
#include "ocp/problem/problem.h"

namespace apps {

struct LoadedProblem {
  ProblemSpec spec;
  std::vector<std::string> overrides;  // the --set assignments applied
  std::shared_ptr<const dae::DescriptorModel> model;
  ocp::Problem problem;
  // The file's resolved tree (overrides applied, repeats expanded): read again at other values
  // of its design variables and final time (apps/problem_family.h).
  YAML::Node tree;
};

// Reads, overrides, parses, builds the model and the problem. Throws common::InputError with the
// file in every message; warns on stderr about each unused parameter once the problem is
// built.
LoadedProblem LoadProblem(const std::string& file, const std::vector<std::string>& overrides);

// The output grid of trajectory.csv: the control grid nodes t0 .. tf; for the cubic spline
// also 3 equally spaced points inside each interval (its nodes alone would draw a spline of
// 20 intervals as 20 straight pieces).
std::vector<double> OutputTimes(const LoadedProblem& p);
std::vector<double> OutputTimes(const ocp::Problem& problem);

struct SimulationResult {
  bool ok = false;
  std::string message;  // on failure: what the integrator said
  dae::ConsistentState initial;
  dae::Trajectory trajectory;
  double cost = 0.0;           // J = terminal + running
  double running_cost = 0.0;   // 1/2 integral r dt
  double terminal_cost = 0.0;  // h(q(tf), v(tf))
  double max_constraint_violation = 0.0;  // max over the output grid of |Phi| and |Phi_q v|
  double wall_seconds = 0.0;
};

// J of the control u by the one rule of ocp::EvaluateCost (ocp/objective/cost_evaluation.h),
// with the file's integrator options, sampled on OutputTimes(p): the J a solve reports for the
// same control. Throws common::InputError naming the file when the initial state cannot be made
// consistent; a failed integration is !ok with the message.
SimulationResult Simulate(const LoadedProblem& p, const ocp::CostControl& u);

// The file's initial guess as a control function.
std::unique_ptr<ocp::CostControl> InitialGuessControl(const LoadedProblem& p);

// The control of the file's parameterisation with coefficients c (size num_parameters).
std::unique_ptr<ocp::CostControl> CoefficientControl(const LoadedProblem& p,
                                                         const Eigen::VectorXd& c);

// The coefficients a solve wrote into its summary.json ("control.coefficients"): exact for
// every kind, where a trajectory.csv's samples are not for the cubic spline. Throws common::InputError
// naming the file when they are missing or the summary's control (kind, intervals, count)
// differs from the problem's.
Eigen::VectorXd CoefficientsFromSummary(const LoadedProblem& p, const std::string& summary);

// The final time and design variables a solve of a file with a free tf or `variables:` wrote into
// its summary.json ("tf", "variables"), as --set overrides of their starts, so that a replay
// simulates the problem the coefficients belong to (empty when the summary has neither).
// Throws common::InputError naming the file when it cannot be read.
std::vector<std::string> DesignOverridesFromSummary(const std::string& summary);

// Whether a --controls path names a summary.json (any *.json) rather than a CSV.
bool IsJsonPath(const std::string& path);

// A control read from a CSV file with a column t and one column per input (other columns are
// ignored, so a trajectory.csv of an earlier run works): linear interpolation in t, constant
// beyond the first and last rows, breakpoints at the interior sample times. Throws common::InputError
// naming the file when a column is missing or t is not increasing.
std::unique_ptr<ocp::CostControl> TabulatedControlFromCsv(const LoadedProblem& p,
                                                              const std::string& csv);

}  // namespace apps
