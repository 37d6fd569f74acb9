// Free final time and co-design solves (docs/free-time-and-codesign.md): a minimum-time swing
// with only a final-time cost and a terminal penalty, solved by projected L-BFGS on its box
// (|u| <= 150 N m, tf in [0.2, 3]), checked with the free-final-time condition of Pontryagin's
// principle on the result, and the outputs of a free-tf solve (tf in summary.json,
// trajectory.csv in real time).
//
// The condition: with H = g + p^T x' and the costate p = -F_y'^T a (the adjoint a of
// docs/design.md §4.1), H(t) = g - a_q^T v - a_v^T M v', and for J = w (tf - t0) + h(x(tf))
// + integral g dt an interior optimal tf has w + H(tf) = 0. The optimiser only sees the time
// average of H (dJ/dtf = w + (1/T) integral H dt, §3); H at tf is an independent check,
// exact for the continuous problem and up to the control's discretisation here.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/loaded_problem.h"
#include "apps/problem_family.h"
#include "ocp/adjoint/augmented_system.h"
#include "ocp/solve_parametric.h"
#include "tests/apps/run_dmoc.h"

namespace apps_test {
namespace {

// The pendulum of PD-2b (m = 10, l = 1) from hanging at rest to theta = -pi/2 + 1 at rest.
const char* kMinimumTimeSwing = R"(
name: swing-free-tf
parameters:
  m: 10
  l: 1
  theta0: -pi/2
  theta_d: -pi/2 + 1.0
  alpha: 100
bodies:
  rod:
    mass: m
    inertia: m*l^2/3
    position: [l*cos(theta0), l*sin(theta0)]
    angle: theta0
joints:
  pin: {type: revolute, body: rod, point: [-l, 0], other: ground, other_point: [0, 0]}
inputs:
  u: {type: torque, body: rod}
initial_state:
  hold: [rod.theta, rod.omega]
horizon: {t0: 0, tf: free, start: 1.0, lower: 0.2, upper: 3}
control:
  parameterization: piecewise_constant
  intervals: 10
  initial_guess: {u: 0}
  bounds: {u: [-150, 150]}
cost:
  terminal:
    - {type: final_time, weight: 1}
    - {type: position, target: {rod.theta: theta_d}, weight: alpha}
    - {type: velocity, target: {rod.omega: 0}, weight: alpha}
solver:
  method: lbfgs
  max_iterations: 300
  gradient_tolerance: 1e-8
  integrator: {formulation: ggl, rtol: 1e-10, atol: 1e-12}
)";

// H = g - a_q^T v - a_v^T M v' at output column k.
double Hamiltonian(const ocp::Problem& problem, const ocp::Solution& s, int k) {
  const dae::DescriptorModel& model = *problem.model;
  const int nq = model.nq();
  const Eigen::VectorXd q = s.trajectory.q.col(k), v = s.trajectory.v.col(k);
  const Eigen::VectorXd u = s.trajectory.u.col(k);
  ocp::AugmentedSystem augmented(model);
  Eigen::VectorXd lambda, accel;
  augmented.Solve(q, v, u, &lambda, &accel);
  const Eigen::VectorXd a = s.adjoint.a.col(k);
  const double g = problem.MakeCost().Running(q, v, lambda, u);
  return g - a.segment(0, nq).dot(v) -
         a.segment(nq, nq).dot(model.mass_diagonal().cwiseProduct(accel));
}

TEST(FreeFinalTime, MinimumTimeSwingWithATerminalPenalty) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/swing.yaml", kMinimumTimeSwing);
  const apps::LoadedProblem p = apps::LoadProblem(dir + "/swing.yaml", {});
  const apps::FileProblemFamily family(p.tree, p.spec.file, p.spec);
  ocp::SolverOptions options = p.spec.solver.options;
  ocp::SolverSummary summary;
  ocp::ParametricSolution result;
  ocp::SolveParametric(options, family, family.Space(), p.spec.tf, Eigen::VectorXd(),
                       [](const ocp::Problem& q) { return apps::OutputTimes(q); }, &summary,
                       &result);
  ASSERT_EQ(summary.termination_type, ocp::TerminationType::kConverged) << summary.message;
  ASSERT_TRUE(result.solution.ok) << result.solution.message;
  // Interior: the bound on tf is not what stops it, and the swing nearly arrives.
  EXPECT_GT(result.tf, 0.3);
  EXPECT_LT(result.tf, 1.0);
  EXPECT_LT(result.solution.terminal_cost, 1e-3);
  EXPECT_NEAR(result.solution.cost, result.tf + result.solution.terminal_cost, 1e-12);
  // dJ/dtf at the optimum (the optimiser's stationarity) and the pointwise condition at tf.
  const int nc = static_cast<int>(result.solution.coefficients.size());
  EXPECT_LT(std::abs(result.gradient[nc]), 1e-6);
  const int last = static_cast<int>(result.solution.trajectory.t.size()) - 1;
  EXPECT_DOUBLE_EQ(result.solution.trajectory.t[last], result.tf);
  const double h_tf = Hamiltonian(result.problem, result.solution, last);
  // The solve's own report of the condition (ocp/objective/hamiltonian.h) is this H.
  ASSERT_TRUE(result.free_time.computed);
  EXPECT_NEAR(result.free_time.hamiltonian_tf, h_tf, 1e-12 * std::abs(h_tf));
  EXPECT_NEAR(result.free_time.residual, 1.0 + h_tf, 1e-12 * std::abs(h_tf));
  // The control is constant on the last interval (at its bound), so H is constant there: at
  // its begin (the output grid's node before tf, right limits) it is H(tf) to the
  // integration's accuracy.
  EXPECT_NEAR(result.solution.coefficients[nc - 1], -150.0, 1e-9);
  EXPECT_NEAR(Hamiltonian(result.problem, result.solution, last - 1), h_tf,
              1e-6 * std::abs(h_tf));
  // The pointwise condition holds up to the control's discretisation (10 constant pieces, one
  // of them across the switch; measured 1 + H(tf) = 0.023).
  EXPECT_NEAR(1.0 + h_tf, 0.0, 0.05) << "H(tf) = " << h_tf;
}

TEST(FreeFinalTime, SolveWritesTfAndRealTime) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/swing.yaml", kMinimumTimeSwing);
  // A few iterations: what is checked is where tf goes in the outputs (exit 1: not converged).
  const RunResult r = RunDmoc("solve '" + dir + "/swing.yaml' --quiet --set solver.max_iterations=8 "
                              "--out '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  const nlohmann::json s = nlohmann::json::parse(ReadFile(dir + "/out/summary.json"));
  const double tf = s["tf"].get<double>();
  EXPECT_NE(tf, 1.0);  // moved from its start
  EXPECT_DOUBLE_EQ(s["control"]["tf"].get<double>(), tf);
  EXPECT_NEAR(s["J_final_time"].get<double>(), tf, 1e-14);
  ASSERT_TRUE(s.contains("free_final_time"));  // the condition on the returned point
  EXPECT_TRUE(s["free_final_time"]["H_tf"].is_number());
  // trajectory.csv in real time: its last row is at tf.
  const std::string csv = ReadFile(dir + "/out/trajectory.csv");
  const size_t last_line = csv.rfind('\n', csv.size() - 2);
  EXPECT_NEAR(std::stod(csv.substr(last_line + 1)), tf, 1e-12 * tf);
  // simulate --controls summary.json replays the solve at its tf: the same J.
  const RunResult sim = RunDmoc("simulate '" + dir + "/swing.yaml' --controls '" + dir +
                                "/out/summary.json' --out '" + dir + "/sim'");
  ASSERT_EQ(sim.exit_code, 0) << sim.out << sim.err;
  const nlohmann::json replay = nlohmann::json::parse(ReadFile(dir + "/sim/summary.json"));
  EXPECT_NEAR(replay["J"].get<double>(), s["J"].get<double>(), 1e-9 * s["J"].get<double>());
  EXPECT_DOUBLE_EQ(replay["control"]["tf"].get<double>(), tf);
}

}  // namespace
}  // namespace apps_test

namespace apps_test {
namespace {

// Bad input is exit 2 with one line naming the entry.
struct BadCase {
  const char* extra;     // appended to the swing file
  const char* set;       // applied to it
  const char* expected;  // in the message
};

class DesignInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(DesignInput, IsRefusedNamingTheEntry) {
  const std::string dir = MakeTempDir();
  WriteFile(dir + "/swing.yaml", std::string(kMinimumTimeSwing) + GetParam().extra);
  const RunResult r = RunDmoc(std::string("solve '") + dir + "/swing.yaml' --quiet " +
                              GetParam().set + " --out '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(GetParam().expected), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    FreeFinalTime, DesignInput,
    ::testing::Values(
        BadCase{"", "--set horizon.start=5", "horizon.start: must lie in [lower, upper]"},
        BadCase{"", "--set horizon.lower=0", "horizon.lower: must be greater than t0"},
        BadCase{"", "--set solver.method=sweep", "solver.method: a problem with design variables"},
        // The horizon may not depend on a variable (its sensitivity is the free tf's).
        BadCase{"variables: {w: {start: 1}}\n", "--set horizon.upper=3*w",
                "horizon.upper: depends on variable 'w'"},
        BadCase{"variables: {m: {start: 1}}\n", "", "variables.m: 'm' is already a parameter"},
        BadCase{"variables: {w: {start: 5, lower: 0, upper: 2}}\n", "",
                "variables.w.start: must lie in [lower, upper]"}));

}  // namespace
}  // namespace apps_test
