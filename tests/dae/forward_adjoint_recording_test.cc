// With record_for_adjoint every segment's IDAS memory holds its own checkpoints, so a backward
// problem can be integrated on it (what ocp:: does with the adjoint DAE). Smoke test of that
// contract with the simplest backward problem, yB' = -theta(t): integrated from each segment's
// end to its begin (yB(end) = 0) it gives the integral of theta over the segment, which must add
// up to the forward quadrature of theta.
#include <gtest/gtest.h>
#include <idas/idas.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

#include "testing/catalogue_models.h"
#include "dae/forward_integrator.h"
#include "tests/dae/forward_test_util.h"

namespace dae {
namespace {

class ThetaIntegrand : public QuadratureIntegrand {
 public:
  int size() const override { return 1; }
  void Eval(double, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd&,
            const Eigen::VectorXd&, Eigen::VectorXd* out) const override {
    *out = Eigen::VectorXd::Constant(1, q[2]);
  }
};

// rB = yB' + theta, theta = y[2] of the forward solution IDAS interpolates from the checkpoints.
int BackwardResidual(double, N_Vector y, N_Vector, N_Vector, N_Vector ypB, N_Vector rB, void*) {
  NV_Ith_S(rB, 0) = NV_Ith_S(ypB, 0) + NV_Ith_S(y, 2);
  return 0;
}

TEST(ForwardAdjointRecording, BackwardIntegralsOnEverySegmentAddUp) {
  const DescriptorModel model = MakePendulum(10.0, 1.0, -0.5236, 1.0);
  const testing::PiecewiseConstant u({0.0, 0.3, 0.7, 1.0}, {Eigen::VectorXd::Constant(1, 10.0),
                                                            Eigen::VectorXd::Constant(1, -20.0),
                                                            Eigen::VectorXd::Constant(1, 5.0)});
  ForwardIntegrator integrator(model, testing::Options(Formulation::kGGL, 1e-10, 1e-12));
  const ConsistentState s0 =
      integrator.MakeConsistent(0.0, model.InitialPositions(), model.InitialVelocities(), u);
  ThetaIntegrand theta;
  Trajectory tr;
  const IntegrationResult r =
      integrator.Solve(s0, 1.0, u, {0.0, 1.0}, &theta, &tr, /*record_for_adjoint=*/true);
  ASSERT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;
  ASSERT_EQ(integrator.num_segments(), 3);

  SUNContext ctx = integrator.sun_context();
  double total = 0.0;
  for (int k = 0; k < integrator.num_segments(); ++k) {
    void* mem = integrator.segment_memory(k);
    int which = -1;
    ASSERT_EQ(IDACreateB(mem, &which), IDA_SUCCESS);
    N_Vector yb = N_VNew_Serial(1, ctx), ypb = N_VNew_Serial(1, ctx);
    NV_Ith_S(yb, 0) = 0.0;
    NV_Ith_S(ypb, 0) = -integrator.segment_end_state(k).q[2];
    ASSERT_EQ(IDAInitB(mem, which, BackwardResidual, integrator.segment_end(k), yb, ypb),
              IDA_SUCCESS);
    ASSERT_EQ(IDASStolerancesB(mem, which, 1e-10, 1e-12), IDA_SUCCESS);
    SUNMatrix a = SUNDenseMatrix(1, 1, ctx);
    SUNLinearSolver ls = SUNLinSol_Dense(yb, a, ctx);
    ASSERT_EQ(IDASetLinearSolverB(mem, which, ls, a), IDA_SUCCESS);
    ASSERT_EQ(IDASolveB(mem, integrator.segment_begin(k), IDA_NORMAL), IDA_SUCCESS);
    double t = 0.0;
    ASSERT_EQ(IDAGetB(mem, which, &t, yb, ypb), IDA_SUCCESS);
    EXPECT_DOUBLE_EQ(t, integrator.segment_begin(k));
    total += NV_Ith_S(yb, 0);
    SUNLinSolFree(ls);
    SUNMatDestroy(a);
    N_VDestroy(yb);
    N_VDestroy(ypb);
  }
  ASSERT_EQ(tr.quadratures.size(), 1u);
  EXPECT_NEAR(total, tr.quadratures[0], 1e-9 * std::abs(tr.quadratures[0]));
}

}  // namespace
}  // namespace dae
