// Integration across the continuous breakpoints of a piecewise-linear control
// (IntegratorOptions::restart_at_continuous_breakpoints = false): the arm MP-3a with a
// piecewise-linear torque whose slope jumps at every node, against the minimal-coordinate model
// integrated node by node (CVODE at 1e-12), with and without restarts; what the segments are in
// each mode; a jump of u still restarts.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <idas/idas.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "testing/catalogue_models.h"
#include "dae/consistent_state.h"
#include "dae/forward_integrator.h"
#include "dae/idas_util.h"
#include "problems/minimal/minimal_two_link_arm.h"
#include "tests/dae/forward_test_util.h"

namespace dae {
namespace {

constexpr int kIntervals = 20;
constexpr double kTf = 1.0;

// Linear between node values on a uniform grid; optionally a jump at one node (the piece after
// it is shifted by `jump`), so that IsContinuousAt is false there.
class PiecewiseLinear : public ControlFunction {
 public:
  // smooth: node values of a linear function (no kinks); otherwise of sines (the slope jumps).
  PiecewiseLinear(int intervals, int jump_node, double jump, bool smooth = false)
      : n_(intervals), jump_node_(jump_node), jump_(jump), smooth_(smooth) {}
  int nu() const override { return 2; }
  std::vector<double> Breakpoints() const override {
    std::vector<double> b;
    for (int k = 1; k < n_; ++k) b.push_back(Node(k));
    return b;
  }
  bool IsContinuousAt(int i) const override { return i + 1 != jump_node_ || jump_ == 0.0; }
  void Eval(double t, int segment, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    const int k = std::min(segment, n_ - 1);
    const double s = (t - Node(k)) / (kTf / n_);
    const Eigen::Vector2d a = Value(k, k), b = Value(k + 1, k);
    *u = (1.0 - s) * a + s * b;
    if (u_dot) *u_dot = (b - a) / (kTf / n_);
  }
  // Value at node k as seen from piece `piece` (the jump shifts the pieces from jump_node_ on).
  Eigen::Vector2d Value(int k, int piece) const {
    const double t = Node(k);
    Eigen::Vector2d v = smooth_
                            ? Eigen::Vector2d(1.0 + t, -0.5 * t)
                            : Eigen::Vector2d(2.0 * std::sin(2 * M_PI * t), std::cos(3 * M_PI * t));
    if (jump_node_ > 0 && piece >= jump_node_) v[0] += jump_;
    return v;
  }
  double Node(int k) const { return kTf * k / n_; }

 private:
  int n_, jump_node_;
  double jump_;
  bool smooth_;
};

class ControlCost : public QuadratureIntegrand {
 public:
  int size() const override { return 1; }
  void Eval(double, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
            const Eigen::VectorXd& u, Eigen::VectorXd* out) const override {
    out->setConstant(1, u.squaredNorm());
  }
};

struct RunResult {
  Trajectory tr;
  int segments = 0;
  std::vector<std::vector<double>> stops;
  std::vector<int> first_piece;
};

RunResult Simulate(const PiecewiseLinear& u, bool restart, bool record = false,
                   bool quadrature_across_segments = false) {
  const DescriptorModel model = MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6);
  IntegratorOptions o;  // the defaults: GGL, rtol 1e-9, atol 1e-11
  o.restart_at_continuous_breakpoints = restart;
  o.quadrature_across_segments = quadrature_across_segments;
  ForwardIntegrator integrator(model, o);
  const ConsistentState x0 = integrator.MakeConsistent(0.0, model.InitialPositions(),
                                                       model.InitialVelocities(), u);
  RunResult r;
  ControlCost cost;
  const IntegrationResult res = integrator.Solve(x0, kTf, u, testing::Grid(0, kTf, 2 * kIntervals),
                                                 &cost, &r.tr, record);
  EXPECT_EQ(res.status, IntegrationStatus::kSuccess) << res.message;
  r.segments = integrator.num_segments();
  for (int k = 0; k < r.segments; ++k) {
    r.stops.push_back(integrator.segment_breakpoints(k));
    r.first_piece.push_back(integrator.segment_first_control_piece(k));
  }
  return r;
}

// The minimal model integrated interval by interval (no CVODE step across a kink), on the grid
// with two outputs per interval.
testing::Comparison CompareWithMinimal(const PiecewiseLinear& u, const Trajectory& tr) {
  const problems::MinimalTwoLinkArm mm;
  Eigen::VectorXd x = Eigen::Vector4d(-M_PI / 3, -M_PI / 6, 0, 0);
  Eigen::MatrixXd xs(4, 2 * kIntervals + 1);
  std::vector<Eigen::VectorXd> us(2 * kIntervals + 1);
  xs.col(0) = x;
  for (int k = 0; k < kIntervals; ++k) {
    auto uk = [&u, k](double t) {
      Eigen::VectorXd v;
      u.Eval(t, k, &v, nullptr);
      return v;
    };
    const double a = u.Node(k), b = u.Node(k + 1);
    const problems::MinimalSolution s = problems::SimulateMinimal(mm, uk, x, {a, 0.5 * (a + b), b});
    EXPECT_TRUE(s.ok);
    us[2 * k] = uk(a);
    us[2 * k + 1] = uk(0.5 * (a + b));
    xs.col(2 * k + 1) = s.x.col(1);
    xs.col(2 * k + 2) = s.x.col(2);
    x = s.x.col(2);
  }
  us[2 * kIntervals] = u.Value(kIntervals, kIntervals - 1);
  return testing::Compare(mm, tr, xs, us);
}

TEST(MergedSegments, DefaultRestartsAtEveryNode) {
  const PiecewiseLinear u(kIntervals, 0, 0.0);
  const RunResult r = Simulate(u, /*restart=*/true);
  EXPECT_EQ(r.segments, kIntervals);
  for (int k = 0; k < r.segments; ++k) {
    EXPECT_TRUE(r.stops[k].empty());
    EXPECT_EQ(r.first_piece[k], k);
  }
}

TEST(MergedSegments, OneSegmentAcrossContinuousNodesAsAccurateAndCheaper) {
  const PiecewiseLinear u(kIntervals, 0, 0.0);
  const RunResult restarted = Simulate(u, true);
  const RunResult merged = Simulate(u, false);
  ASSERT_EQ(merged.segments, 1);
  ASSERT_EQ(merged.stops[0].size(), static_cast<size_t>(kIntervals - 1));
  for (int k = 1; k < kIntervals; ++k) EXPECT_DOUBLE_EQ(merged.stops[0][k - 1], u.Node(k));
  EXPECT_EQ(merged.first_piece[0], 0);
  for (const RunResult* r : {&restarted, &merged}) {
    const testing::Comparison c = CompareWithMinimal(u, r->tr);
    EXPECT_LT(c.max_theta_error, 1e-7);
    EXPECT_LT(c.relative_lambda_error(), 1e-6);
    EXPECT_LT(c.max_phi, 1e-10);
    EXPECT_LT(c.max_phi_dot, 1e-8);
  }
  // The integral of |u|^2 (exactly computable: quadratic on each piece).
  double exact = 0.0;
  const double h = kTf / kIntervals;
  for (int k = 0; k < kIntervals; ++k) {
    const Eigen::Vector2d a = u.Value(k, k), b = u.Value(k + 1, k);
    exact += h / 3.0 * (a.squaredNorm() + a.dot(b) + b.squaredNorm());
  }
  EXPECT_NEAR(restarted.tr.quadratures[0], exact, 1e-8 * exact);
  EXPECT_NEAR(merged.tr.quadratures[0], exact, 1e-8 * exact);
  // Each kink still costs steps (the solution's v'' jumps: BDF windows across it lose their
  // order), about as many as a restart: measured 1372 merged / 1408 with restarts (and
  // 1404 / 1327 after round-off-level changes: the step counts are that sensitive).
  EXPECT_LT(merged.tr.stats.steps, 1.25 * restarted.tr.stats.steps);
}

TEST(MergedSegments, NoKinksNoCostFromTheBreakpoints) {
  const PiecewiseLinear u(kIntervals, 0, 0.0, /*smooth=*/true);
  const RunResult restarted = Simulate(u, true);
  const RunResult merged = Simulate(u, false);
  for (const RunResult* r : {&restarted, &merged}) {
    const testing::Comparison c = CompareWithMinimal(u, r->tr);
    EXPECT_LT(c.max_theta_error, 1e-7);
    EXPECT_LT(c.relative_lambda_error(), 1e-6);
  }
  // The same signal without breakpoints: the stops cost nothing either.
  const DescriptorModel model = MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6);
  ForwardIntegrator integrator(model, IntegratorOptions());
  FunctionControl smooth(
      2, [](double t) { return Eigen::Vector2d(1.0 + t, -0.5 * t).eval(); },
      [](double) { return Eigen::Vector2d(1.0, -0.5).eval(); });
  Trajectory tr;
  ASSERT_EQ(integrator
                .Solve(integrator.MakeConsistent(0.0, model.InitialPositions(),
                                                 model.InitialVelocities(), smooth),
                       kTf, smooth, testing::Grid(0, kTf, 2 * kIntervals), nullptr, &tr)
                .status,
            IntegrationStatus::kSuccess);
  // Measured (20 intervals): 1118 steps with restarts, 783 merged, 764 without breakpoints.
  EXPECT_LT(merged.tr.stats.steps, 0.8 * restarted.tr.stats.steps);
  EXPECT_LT(merged.tr.stats.steps, 1.1 * tr.stats.steps);
}

// The integral of |u|^2 with the quadrature continued across the restarts: the same value
// (to the tolerance, now relative to the whole integral), no more steps.
TEST(MergedSegments, QuadratureAcrossSegments) {
  const PiecewiseLinear u(kIntervals, 0, 0.0);
  double exact = 0.0;
  const double h = kTf / kIntervals;
  for (int k = 0; k < kIntervals; ++k) {
    const Eigen::Vector2d a = u.Value(k, k), b = u.Value(k + 1, k);
    exact += h / 3.0 * (a.squaredNorm() + a.dot(b) + b.squaredNorm());
  }
  const RunResult per_segment = Simulate(u, true);
  const RunResult total = Simulate(u, true, false, /*quadrature_across_segments=*/true);
  EXPECT_EQ(total.segments, kIntervals);
  EXPECT_NEAR(per_segment.tr.quadratures[0], exact, 1e-8 * exact);
  EXPECT_NEAR(total.tr.quadratures[0], exact, 1e-7 * exact);
}

// Where the quadrature's error test decides the steps (PD-2b's reaction-force cost, scaled to
// ~1 as ocp:: does, 100 restarts), continuing it across the segments saves steps.
class ReactionCost : public QuadratureIntegrand {
 public:
  explicit ReactionCost(const DescriptorModel& model) : model_(model), data_(model.CreateData()) {}
  int size() const override { return 1; }
  void Eval(double, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd&,
            const Eigen::VectorXd& u, Eigen::VectorXd* out) const override {
    SolveAugmentedSystem(model_, q, v, u, &data_, &a_, &lambda_);
    out->setConstant(1, 0.5 * (u.squaredNorm() + lambda_.squaredNorm()) / 8000.0);
  }

 private:
  const DescriptorModel& model_;
  mutable ModelData data_;
  mutable Eigen::VectorXd a_, lambda_;
};

TEST(MergedSegments, QuadratureAcrossSegmentsSavesSteps) {
  const DescriptorModel model = MakePendulum(10, 1, -0.5236, 1);
  class Swing : public ControlFunction {
   public:
    int nu() const override { return 1; }
    std::vector<double> Breakpoints() const override {
      std::vector<double> b;
      for (int k = 1; k < 100; ++k) b.push_back(0.01 * k);
      return b;
    }
    void Eval(double t, int k, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
      const double a = 20 * std::sin(2 * M_PI * 0.01 * k);
      const double b = 20 * std::sin(2 * M_PI * 0.01 * (k + 1));
      u->setConstant(1, a + (b - a) * (t - 0.01 * k) / 0.01);
      if (u_dot) u_dot->setConstant(1, (b - a) / 0.01);
    }
  } u;
  ReactionCost cost(model);
  double j[2];
  long steps[2];
  for (int across = 0; across < 2; ++across) {
    IntegratorOptions o;
    o.quadrature_across_segments = across == 1;
    ForwardIntegrator integrator(model, o);
    const ConsistentState x0 = integrator.MakeConsistent(
        0.0, model.InitialPositions(), model.InitialVelocities(), u, {2}, {2});
    Trajectory tr;
    ASSERT_EQ(integrator.Solve(x0, 1.0, u, {}, &cost, &tr).status, IntegrationStatus::kSuccess);
    j[across] = tr.quadratures[0];
    steps[across] = tr.stats.steps;
  }
  // Measured: 3090 -> 2501 steps, J 1.03253043 and 1.032530398 (3e-8 relative).
  EXPECT_LT(steps[1], 0.85 * steps[0]);
  EXPECT_NEAR(j[1], j[0], 1e-7 * j[0]);
}

TEST(MergedSegments, AJumpStillRestarts) {
  const int jump_node = kIntervals / 2;
  const PiecewiseLinear u(kIntervals, jump_node, 0.5);
  const RunResult r = Simulate(u, false);
  ASSERT_EQ(r.segments, 2);
  EXPECT_EQ(r.stops[0].size(), static_cast<size_t>(jump_node - 1));
  EXPECT_EQ(r.stops[1].size(), static_cast<size_t>(kIntervals - jump_node - 1));
  EXPECT_EQ(r.first_piece[0], 0);
  EXPECT_EQ(r.first_piece[1], jump_node);
  const testing::Comparison c = CompareWithMinimal(u, r.tr);
  EXPECT_LT(c.max_theta_error, 1e-7);
  EXPECT_LT(c.relative_lambda_error(), 1e-6);
  // At the jump node the right limit is reported.
  EXPECT_DOUBLE_EQ(r.tr.u(0, 2 * jump_node), u.Value(jump_node, jump_node)[0]);
}

// IDASolveF (checkpointing) takes a slightly different step sequence than IDASolve across the
// interior output times (measured: 1e-9 apart), both within the tolerances.
TEST(MergedSegments, RecordingForTheAdjointIsAsAccurate) {
  const PiecewiseLinear u(kIntervals, 0, 0.0);
  const RunResult recorded = Simulate(u, false, /*record=*/true);
  EXPECT_EQ(recorded.segments, 1);
  const testing::Comparison c = CompareWithMinimal(u, recorded.tr);
  EXPECT_LT(c.max_theta_error, 1e-7);
  EXPECT_LT(c.relative_lambda_error(), 1e-6);
}

// A backward IDAS problem on the merged segment (y_B' = 1, only to make IDAS re-integrate the
// forward problem between its checkpoints, without the forward pass's stops): every residual
// evaluation must still use the control piece that contains its time.
class CheckedPiecewiseLinear : public PiecewiseLinear {
 public:
  using PiecewiseLinear::PiecewiseLinear;
  void Eval(double t, int segment, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    const double tol = 1e-9;
    if (t < Node(segment) - tol || t > Node(segment + 1) + tol) ++wrong_piece;
    PiecewiseLinear::Eval(t, segment, u, u_dot);
  }
  mutable int wrong_piece = 0;
};

int BackwardResidual(double, N_Vector, N_Vector, N_Vector, N_Vector yp_b, N_Vector r_b, void*) {
  N_VGetArrayPointer(r_b)[0] = N_VGetArrayPointer(yp_b)[0] - 1.0;
  return 0;
}

TEST(MergedSegments, ReintegrationForTheAdjointUsesThePieceOfEachTime) {
  const CheckedPiecewiseLinear u(kIntervals, 0, 0.0);
  const DescriptorModel model = MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6);
  IntegratorOptions o;
  o.restart_at_continuous_breakpoints = false;
  o.checkpoint_steps = 50;
  ForwardIntegrator integrator(model, o);
  const ConsistentState x0 = integrator.MakeConsistent(0.0, model.InitialPositions(),
                                                       model.InitialVelocities(), u);
  Trajectory tr;
  ASSERT_EQ(integrator.Solve(x0, kTf, u, {}, nullptr, &tr, /*record=*/true).status,
            IntegrationStatus::kSuccess);
  ASSERT_EQ(integrator.num_segments(), 1);
  EXPECT_EQ(u.wrong_piece, 0);

  void* mem = integrator.segment_memory(0);
  SUNContext ctx = integrator.sun_context();
  int which = -1;
  ASSERT_GE(IDACreateB(mem, &which), 0);
  NVectorPtr y_b = MakeNVector(1, ctx), yp_b = MakeNVector(1, ctx);
  N_VConst(1.0, yp_b.get());
  ASSERT_GE(IDAInitB(mem, which, &BackwardResidual, kTf, y_b.get(), yp_b.get()), 0);
  ASSERT_GE(IDASStolerancesB(mem, which, 1e-8, 1e-10), 0);
  SunMatrixPtr a(SUNDenseMatrix(1, 1, ctx));
  SunLinearSolverPtr ls(SUNLinSol_Dense(y_b.get(), a.get(), ctx));
  ASSERT_GE(IDASetLinearSolverB(mem, which, ls.get(), a.get()), 0);
  ASSERT_GE(IDASolveB(mem, 0.0, IDA_NORMAL), 0);
  double t = 0.0;
  ASSERT_GE(IDAGetB(mem, which, &t, y_b.get(), yp_b.get()), 0);
  EXPECT_NEAR(N_VGetArrayPointer(y_b.get())[0], -kTf, 1e-8);  // y_B(0) = 0 - (tf - 0)
  EXPECT_EQ(u.wrong_piece, 0);
}

}  // namespace
}  // namespace dae
