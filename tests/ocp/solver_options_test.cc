// SolverOptions::IsValid, the SolverSummary reports, the iteration log format, and the input
// checks of ocp::Minimize.
#include "ocp/solver_options.h"

#include <functional>
#include <sstream>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_objectives.h"
#include "common/input_error.h"
#include "ocp/minimizers/minimize.h"
#include "ocp/solver_summary.h"

namespace ocp_test {
namespace {

using ocp::Method;
using ocp::SolverOptions;
using ocp::SolverSummary;

TEST(SolverOptions, DefaultsAreValid) {
  std::string error = "untouched";
  EXPECT_TRUE(SolverOptions().IsValid(&error));
  EXPECT_EQ(error, "untouched");
}

TEST(SolverOptions, EachBadValueIsRejectedByName) {
  struct Case {
    const char* name;
    std::function<void(SolverOptions*)> spoil;
  };
  const std::vector<Case> cases = {
      {"method", [](SolverOptions* o) { o->method = static_cast<Method>(7); }},
      {"max_iterations", [](SolverOptions* o) { o->max_iterations = -1; }},
      {"max_evaluations", [](SolverOptions* o) { o->max_evaluations = 0; }},
      {"gradient_tolerance", [](SolverOptions* o) { o->gradient_tolerance = -1e-6; }},
      {"gradient_tolerance", [](SolverOptions* o) { o->gradient_tolerance = std::nan(""); }},
      {"cost_tolerance", [](SolverOptions* o) { o->cost_tolerance = -1.0; }},
      {"time_limit_seconds", [](SolverOptions* o) { o->time_limit_seconds = 0.0; }},
      {"lbfgs_memory", [](SolverOptions* o) { o->lbfgs_memory = 0; }},
      {"gauss_newton_interval",
       [](SolverOptions* o) { o->gauss_newton_interval = -1; }},
      {"line_search_sufficient_decrease",
       [](SolverOptions* o) { o->line_search_sufficient_decrease = 0.0; }},
      {"line_search_curvature", [](SolverOptions* o) { o->line_search_curvature = 1.0; }},
      {"line_search_curvature", [](SolverOptions* o) { o->line_search_curvature = 1e-5; }},
      {"line_search_max_evaluations",
       [](SolverOptions* o) { o->line_search_max_evaluations = 0; }},
      {"line_search_cost_noise", [](SolverOptions* o) { o->line_search_cost_noise = -1.0; }},
      {"sweep_relaxation", [](SolverOptions* o) { o->sweep_relaxation = 0.0; }},
      {"sweep_relaxation", [](SolverOptions* o) { o->sweep_relaxation = kInf; }},
      {"sweep_max_halvings", [](SolverOptions* o) { o->sweep_max_halvings = -1; }},
      {"newton_cg_max_cg_iterations",
       [](SolverOptions* o) { o->newton_cg_max_cg_iterations = 0; }},
      {"newton_cg_max_forcing", [](SolverOptions* o) { o->newton_cg_max_forcing = 1.0; }},
      {"newton_cg_difference_step",
       [](SolverOptions* o) { o->newton_cg_difference_step = 0.0; }},
      {"integrator", [](SolverOptions* o) { o->integrator.rtol = -1.0; }},
  };
  for (const Case& c : cases) {
    SolverOptions options;
    c.spoil(&options);
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << c.name;
    EXPECT_NE(error.find(std::string("SolverOptions.") + c.name), std::string::npos)
        << c.name << ": " << error;
    EXPECT_FALSE(options.IsValid(nullptr)) << c.name;
  }
}

TEST(SolverOptions, MethodNamesRoundTrip) {
  for (Method m : {Method::kLbfgs, Method::kSweep, Method::kNewtonCg}) {
    Method parsed = Method::kSweep;
    ASSERT_TRUE(ocp::ParseMethod(ocp::MethodName(m), &parsed)) << ocp::MethodName(m);
    EXPECT_EQ(parsed, m);
  }
  Method untouched = Method::kSweep;
  EXPECT_FALSE(ocp::ParseMethod("bfgs", &untouched));
  EXPECT_EQ(untouched, Method::kSweep);
}

LqObjective SmallLq(int intervals = 10) {
  return LqObjective(ControlBasis(ControlBasis::kPiecewiseConstant, intervals, 1.0), 10.0,
                     Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0));
}

TEST(Minimize, InvalidInputThrowsInputError) {
  LqObjective lq = SmallLq();
  SolverSummary summary;
  SolverOptions bad;
  bad.lbfgs_memory = 0;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  EXPECT_THROW(ocp::Minimize(bad, &lq, &c, &summary), common::InputError);
  Eigen::VectorXd wrong_size = Eigen::VectorXd::Zero(lq.num_parameters() + 1);
  try {
    ocp::Minimize(SolverOptions(), &lq, &wrong_size, &summary);
    FAIL() << "no throw";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("11 entries"), std::string::npos) << e.what();
  }
  lq.SetBounds(Eigen::VectorXd::Constant(10, 1.0), Eigen::VectorXd::Constant(10, -1.0));
  EXPECT_THROW(ocp::Minimize(SolverOptions(), &lq, &c, &summary), common::InputError);
}

TEST(SolverSummary, IterationLineMatchesTheHeaderColumns) {
  const std::string header = ocp::FormatIterationHeader();
  EXPECT_EQ(header,
            "iter          cost cost_change  |gradient|     |step|      alpha    fwd    bwd"
            "       time");
  ocp::IterationRecord r;
  r.iteration = 12;
  r.cost = 4.9347802;
  r.cost_change = 1.5e-3;
  r.gradient_norm = 2.5e-7;
  r.step_norm = 0.125;
  r.step_size = 1.0;
  r.forward_solves = 17;
  r.backward_solves = 16;
  r.cumulative_time_seconds = 0.25;
  const std::string line = ocp::FormatIterationLine(r);
  EXPECT_EQ(line,
            "  12  4.934780e+00   1.500e-03   2.500e-07  1.250e-01  1.000e+00     17     16"
            "  2.500e-01");
  EXPECT_EQ(line.size(), header.size());
}

TEST(SolverSummary, ReportsTellHowTheSolveEnded) {
  LqObjective lq = SmallLq();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverOptions options;
  std::vector<int> seen;
  options.iteration_callback = [&seen](const ocp::IterationRecord& r) {
    seen.push_back(r.iteration);
  };
  SolverSummary summary;
  ocp::Minimize(options, &lq, &c, &summary);
  ASSERT_EQ(summary.termination_type, ocp::TerminationType::kConverged) << summary.message;
  ASSERT_EQ(seen.size(), summary.iterations.size());
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], static_cast<int>(i));
  EXPECT_EQ(summary.iterations.size(), static_cast<size_t>(summary.num_iterations + 1));
  EXPECT_EQ(summary.initial_cost, summary.iterations.front().cost);
  EXPECT_EQ(summary.final_cost, summary.iterations.back().cost);
  EXPECT_EQ(summary.iterations.back().forward_solves, summary.forward_solves);
  long evaluations = 0;
  for (const auto& r : summary.iterations) evaluations += r.evaluations;
  EXPECT_EQ(evaluations, summary.num_evaluations);

  const std::string brief = summary.BriefReport();
  EXPECT_NE(brief.find("lbfgs: CONVERGENCE"), std::string::npos) << brief;
  EXPECT_NE(brief.find("iterations: " + std::to_string(summary.num_iterations)),
            std::string::npos)
      << brief;
  const std::string full = summary.FullReport();
  EXPECT_NE(full.find(ocp::FormatIterationHeader()), std::string::npos) << full;
  for (const auto& r : summary.iterations)
    EXPECT_NE(full.find(ocp::FormatIterationLine(r)), std::string::npos) << full;
  EXPECT_NE(full.find("Termination:"), std::string::npos);
  EXPECT_NE(full.find(summary.message), std::string::npos);
  EXPECT_NE(full.find("Forward solves"), std::string::npos);
}

TEST(SolverSummary, LogToStdoutPrintsTheTableAsItRuns) {
  LqObjective lq = SmallLq();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverOptions options;
  options.method = Method::kNewtonCg;
  options.log_to_stdout = true;
  SolverSummary summary;
  testing::internal::CaptureStdout();
  ocp::Minimize(options, &lq, &c, &summary);
  const std::string out = testing::internal::GetCapturedStdout();
  std::istringstream lines(out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, ocp::FormatIterationHeader());
  for (const auto& r : summary.iterations) {
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(line, ocp::FormatIterationLine(r));
  }
  EXPECT_FALSE(std::getline(lines, line)) << "extra output: " << line;
}

TEST(SolverSummary, TerminationNames) {
  EXPECT_STREQ(ocp::TerminationTypeName(ocp::TerminationType::kConverged), "CONVERGENCE");
  EXPECT_STREQ(ocp::TerminationTypeName(ocp::TerminationType::kNoConvergence), "NO_CONVERGENCE");
  EXPECT_STREQ(ocp::TerminationTypeName(ocp::TerminationType::kLineSearchFailure),
               "LINE_SEARCH_FAILURE");
  EXPECT_STREQ(ocp::TerminationTypeName(ocp::TerminationType::kEvaluationFailure),
               "EVALUATION_FAILURE");
  EXPECT_STREQ(ocp::TerminationTypeName(ocp::TerminationType::kTimeLimit), "TIME_LIMIT");
  EXPECT_STREQ(ocp::TerminationTypeName(ocp::TerminationType::kNoProgress), "NO_PROGRESS");
}

TEST(Minimize, ZeroIterationsOnlyEvaluates) {
  LqObjective lq = SmallLq();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(lq.num_parameters());
  SolverOptions options;
  options.max_iterations = 0;
  SolverSummary summary;
  ocp::Minimize(options, &lq, &c, &summary);
  EXPECT_EQ(summary.termination_type, ocp::TerminationType::kNoConvergence);
  EXPECT_EQ(summary.num_evaluations, 1);
  EXPECT_EQ(c, Eigen::VectorXd::Zero(lq.num_parameters()));
}

// The seam between ocp::Solve's options and the minimisers': a SolverOptions is a
// MinimizerOptions plus the continuation's and the integrator's settings, which the minimisers
// never see; so the minimiser's part alone gives the same solve, and each part checks its own
// fields under its own name.
static_assert(std::is_base_of<ocp::MinimizerOptions, SolverOptions>::value);
static_assert(std::is_base_of<ocp::ContinuationOptions, SolverOptions>::value);

TEST(MinimizerOptions, AreAllTheMinimisersRead) {
  SolverOptions full;
  full.method = Method::kNewtonCg;
  full.gradient_tolerance = 1e-10;
  full.integrator.rtol = 0.5;             // invalid for the integrator,
  full.continuation_rtol = 2.0;           // and for the continuation:
  full.mesh_continuation_intervals = -3;  // neither is the minimiser's concern
  const ocp::MinimizerOptions narrow = full;
  std::string error;
  EXPECT_FALSE(full.IsValid(&error));
  EXPECT_TRUE(narrow.IsValid(&error)) << error;
  LqObjective a = SmallLq(), b = SmallLq();
  Eigen::VectorXd ca = Eigen::VectorXd::Zero(a.num_parameters()), cb = ca;
  SolverSummary sa, sb;
  ocp::Minimize(narrow, &a, &ca, &sa);
  ocp::Minimize(full, &b, &cb, &sb);
  EXPECT_EQ(sa.termination_type, ocp::TerminationType::kConverged) << sa.message;
  EXPECT_EQ(ca, cb);  // bit for bit: the same inputs reach the minimiser
  EXPECT_EQ(sa.num_iterations, sb.num_iterations);
  EXPECT_EQ(sa.num_evaluations, sb.num_evaluations);
}

TEST(MinimizerOptions, EachPartNamesItself) {
  ocp::MinimizerOptions m;
  m.lbfgs_memory = 0;
  std::string error;
  EXPECT_FALSE(m.IsValid(&error));
  EXPECT_NE(error.find("MinimizerOptions.lbfgs_memory = 0"), std::string::npos) << error;
  ocp::ContinuationOptions c;
  c.continuation_rtol = 1.5;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("ContinuationOptions.continuation_rtol = 1.5"), std::string::npos) << error;
  SolverOptions s;
  s.continuation_rtol = 1.5;
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("SolverOptions.continuation_rtol = 1.5"), std::string::npos) << error;
}

}  // namespace
}  // namespace ocp_test
