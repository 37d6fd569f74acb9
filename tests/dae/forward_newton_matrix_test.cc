// The Newton matrices assembled from the mirrored Jacobian blocks (dae/newton_matrix.h): the
// forward matrix of both formulations against central differences of the residual for every
// catalogue model, the residual against its dense formula, no allocation per call, and the
// generic block assembler (transposes, diagonals, slots, pattern reuse,
// the backward arrangement of docs/design.md §4.1 built from the same blocks).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "testing/catalogue_models.h"
#include "dae/newton_matrix.h"

// Heap allocations of this test binary (glibc: malloc interposed, so Eigen's allocations and
// operator new are both counted), to check that the per-call paths of the residual and the
// Jacobian allocate nothing. Not under a sanitizer: ASan and TSan own malloc themselves, and a
// second interposer calls into glibc before the sanitizer's runtime is initialised.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define DMOC_SANITIZER_OWNS_MALLOC 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define DMOC_SANITIZER_OWNS_MALLOC 1
#endif

namespace {
std::size_t g_allocations = 0;
}  // namespace
#ifndef DMOC_SANITIZER_OWNS_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
}
#endif

namespace dae {
namespace {

// Central differences in the direction (dy, c dy') with step 1e-6: error ~1e-11 relative.
constexpr double kFdTol = 1e-7;

struct ModelCase {
  const char* name;
  DescriptorModel (*make)();
};

DescriptorModel Pendulum() { return MakePendulum(10.0, 1.0, -0.5236, 1.0); }
DescriptorModel Arm() { return MakeTwoLinkArm(1.0, 0.5, 1.0, 0.5, -M_PI / 3.0, -M_PI / 6.0); }
DescriptorModel Sliding() { return MakeSlidingMasses(10.0, 20.0, 5.0, 10.0, 1.0, 2.0); }
DescriptorModel Chain3() { return MakeChain(3); }

class ForwardNewtonMatrixTest : public ::testing::TestWithParam<std::tuple<ModelCase, bool>> {};

TEST_P(ForwardNewtonMatrixTest, MatchesFiniteDifferencesOfTheResidual) {
  const ModelCase mc = std::get<0>(GetParam());
  const bool ggl = std::get<1>(GetParam());
  const DescriptorModel model = mc.make();
  const int nq = model.nq(), nl = model.nlambda();
  const int n = 2 * nq + (ggl ? 2 : 1) * nl;
  ModelData data = model.CreateData();
  JacobianBlocks blocks;
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(nl);
  // Patterns from one evaluation at the initial state, values refilled at a random point.
  FillJacobianBlocks(model, model.InitialPositions(), model.InitialVelocities(),
                     Eigen::VectorXd::Zero(nl), Eigen::VectorXd::Zero(model.nu()),
                     ggl ? &mu : nullptr, &data, &blocks);
  const ForwardNewtonMatrix newton(&blocks, nq, nl, ggl);
  ASSERT_EQ(newton.size(), n);

  std::srand(7);
  const Eigen::VectorXd y = Eigen::VectorXd::Random(n), yp = Eigen::VectorXd::Random(n);
  const Eigen::VectorXd u = Eigen::VectorXd::Random(model.nu());
  if (ggl) mu = y.segment(2 * nq + nl, nl);
  FillJacobianBlocks(model, y.head(nq), y.segment(nq, nq), y.segment(2 * nq, nl), u,
                     ggl ? &mu : nullptr, &data, &blocks);
  const double c = 37.5;  // c_j, as for h ~ 0.03
  const Eigen::MatrixXd jac(newton.ToEigen(c));

  Eigen::MatrixXd fd(n, n);
  Eigen::VectorXd r1(n), r2(n);
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd y1 = y, y2 = y, yp1 = yp, yp2 = yp;
    y1[j] += h;
    y2[j] -= h;
    yp1[j] += c * h;
    yp2[j] -= c * h;
    ForwardResidual(model, ggl, y1, yp1, u, &data, r1);
    ForwardResidual(model, ggl, y2, yp2, u, &data, r2);
    fd.col(j) = (r1 - r2) / (2.0 * h);
  }
  const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
  EXPECT_LT((jac - fd).cwiseAbs().maxCoeff(), kFdTol * scale)
      << mc.name << (ggl ? " ggl" : " index3");
  // Every nonzero of the finite-difference matrix lies in the pattern built at the initial state.
  const BlockSparseAssembler& a = newton.assembler();
  Eigen::MatrixXi in_pattern = Eigen::MatrixXi::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int k = a.col_start()[j]; k < a.col_start()[j + 1]; ++k)
      in_pattern(a.row_index()[k], j) = 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (std::abs(fd(i, j)) > 1e-9 * scale) {
        EXPECT_EQ(in_pattern(i, j), 1) << i << ", " << j;
      }
}

// The residual (first-order element evaluations, no Hessians, sparse loops) against the dense
// formula of newton_matrix.h built from CalcDerivatives, at a random point.
TEST_P(ForwardNewtonMatrixTest, ResidualMatchesTheDenseFormula) {
  const ModelCase mc = std::get<0>(GetParam());
  const bool ggl = std::get<1>(GetParam());
  const DescriptorModel model = mc.make();
  const int nq = model.nq(), nl = model.nlambda();
  const int n = 2 * nq + (ggl ? 2 : 1) * nl;
  std::srand(11);
  const Eigen::VectorXd y = Eigen::VectorXd::Random(n), yp = Eigen::VectorXd::Random(n);
  const Eigen::VectorXd u = Eigen::VectorXd::Random(model.nu());
  const Eigen::VectorXd q = y.head(nq), v = y.segment(nq, nq), lambda = y.segment(2 * nq, nl);
  ModelData full = model.CreateData(), fast = model.CreateData();
  model.CalcDerivatives(q, v, lambda, u, &full);
  model.CalcResidualTerms(q, v, u, &fast);
  EXPECT_LT((full.phi - fast.phi).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((full.f - fast.f).cwiseAbs().maxCoeff(), 1e-13);
  const Eigen::MatrixXd g(full.phi_q);
  EXPECT_LT((g - Eigen::MatrixXd(fast.phi_q)).cwiseAbs().maxCoeff(), 1e-15);
  Eigen::VectorXd expected(n);
  expected.head(nq) = yp.head(nq) - v;
  expected.segment(nq, nq) = model.mass_diagonal().cwiseProduct(yp.segment(nq, nq)) -
                             g.transpose() * lambda - full.f;
  expected.segment(2 * nq, nl) = full.phi;
  if (ggl) {
    expected.head(nq) += g.transpose() * y.segment(2 * nq + nl, nl);
    expected.segment(2 * nq + nl, nl) = g * v;
  }
  Eigen::VectorXd r(n);
  ForwardResidual(model, ggl, y, yp, u, &fast, r);
  EXPECT_LT((r - expected).cwiseAbs().maxCoeff(), 1e-13) << mc.name;
}

// After the first call (which sizes the element workspaces and builds K's pattern) neither the
// residual nor the Jacobian blocks nor the Newton-matrix fill allocate.
TEST_P(ForwardNewtonMatrixTest, ResidualAndJacobianDoNotAllocate) {
  const ModelCase mc = std::get<0>(GetParam());
  const bool ggl = std::get<1>(GetParam());
  const DescriptorModel model = mc.make();
  const int nq = model.nq(), nl = model.nlambda();
  const int n = 2 * nq + (ggl ? 2 : 1) * nl;
  std::srand(3);
  const Eigen::VectorXd y = Eigen::VectorXd::Random(n), yp = Eigen::VectorXd::Random(n);
  const Eigen::VectorXd u = Eigen::VectorXd::Random(model.nu());
  const Eigen::VectorXd q = y.head(nq), v = y.segment(nq, nq), lambda = y.segment(2 * nq, nl);
  const Eigen::VectorXd mu = ggl ? Eigen::VectorXd(y.segment(2 * nq + nl, nl))
                                 : Eigen::VectorXd::Zero(nl);
  ModelData data = model.CreateData();
  JacobianBlocks blocks;
  Eigen::VectorXd r(n);
  ForwardResidual(model, ggl, y, yp, u, &data, r);
  FillJacobianBlocks(model, q, v, lambda, u, ggl ? &mu : nullptr, &data, &blocks);
  const ForwardNewtonMatrix newton(&blocks, nq, nl, ggl);
  std::vector<double> values(newton.nnz());
  std::string error;
  FillJacobianBlocks(model, q, v, lambda, u, ggl ? &mu : nullptr, &data, &blocks);
#ifdef DMOC_SANITIZER_OWNS_MALLOC
  GTEST_SKIP() << "allocations are not counted under a sanitizer (it owns malloc)";
#endif
  const std::size_t before = g_allocations;
  for (int k = 0; k < 3; ++k) {
    ForwardResidual(model, ggl, y, yp, u, &data, r);
    FillJacobianBlocks(model, q, v, lambda, u, ggl ? &mu : nullptr, &data, &blocks);
    const double c = 10.0;
    ASSERT_TRUE(newton.assembler().Fill(&c, values.data(), &error)) << error;
  }
  EXPECT_EQ(g_allocations - before, 0u) << mc.name;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, ForwardNewtonMatrixTest,
                         ::testing::Combine(::testing::Values(ModelCase{"pendulum", Pendulum},
                                                              ModelCase{"arm", Arm},
                                                              ModelCase{"sliding", Sliding},
                                                              ModelCase{"chain3", Chain3}),
                                            ::testing::Bool()),
                         [](const auto& i) {
                           return std::string(std::get<0>(i.param).name) +
                                  (std::get<1>(i.param) ? "_ggl" : "_index3");
                         });

// The generic assembler on small dense-known blocks.
TEST(BlockSparseAssembler, AssemblesSignedScaledTransposedBlocks) {
  SparseMatrix a(2, 3);  // 2 x 3
  a.insert(0, 0) = 1.0;
  a.insert(1, 2) = 2.0;
  a.insert(0, 1) = 3.0;
  a.makeCompressed();
  Eigen::VectorXd d(3);
  d << 4.0, 5.0, 6.0;
  // Blocks: rows {3, 2}, cols {3, 2}:  [[c diag(d) - I, -a^T], [a, 0]]  (a saddle matrix).
  BlockSparseAssembler asmb({3, 2}, {3, 2});
  asmb.AddDiagonal(0, 0, &d, 1.0, /*slot=*/0);
  asmb.AddIdentity(0, 0, -1.0);
  asmb.AddSparse(0, 1, &a, -1.0, /*transpose=*/true);
  asmb.AddSparse(1, 0, &a);
  asmb.BuildPattern();
  EXPECT_EQ(asmb.rows(), 5);
  EXPECT_EQ(asmb.nnz(), 3 + 3 + 3);
  EXPECT_EQ(asmb.num_slots(), 1);
  const double c = 2.0;
  const Eigen::MatrixXd m(asmb.ToEigen(&c));
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(5, 5);
  expected.topLeftCorner(3, 3) = (c * d).asDiagonal();
  expected.topLeftCorner(3, 3) -= Eigen::MatrixXd::Identity(3, 3);
  expected.topRightCorner(3, 2) = -Eigen::MatrixXd(a).transpose();
  expected.bottomLeftCorner(2, 3) = Eigen::MatrixXd(a);
  EXPECT_EQ((m - expected).cwiseAbs().maxCoeff(), 0.0);

  // New values in the same pattern: refilled in place.
  a.coeffRef(1, 2) = -7.0;
  d[1] = 0.5;
  const Eigen::MatrixXd m2(asmb.ToEigen(&c));
  EXPECT_EQ(m2(1, 1), c * 0.5 - 1.0);
  EXPECT_EQ(m2(3 + 1, 2), -7.0);
  EXPECT_EQ(m2(2, 3 + 1), 7.0);

  // An entry outside the pattern is reported, not silently dropped.
  a.insert(1, 0) = 1.0;
  std::vector<double> values(asmb.nnz());
  std::string error;
  EXPECT_FALSE(asmb.Fill(&c, values.data(), &error));
  EXPECT_NE(error.find("outside the pattern"), std::string::npos);
}

// The backward Newton matrix of docs/design.md §4.1 from the same blocks the forward one uses:
// for yB = [p_q, r, p_lambda], [[c M + f_v^T, -I, 0], [K^T, c I, Phi_q^T], [Phi_q, 0, 0]].
// Checked against the forward blocks rearranged densely by hand.
TEST(BlockSparseAssembler, MirroredBackwardMatrixFromTheForwardBlocks) {
  const DescriptorModel model = Arm();
  const int nq = model.nq(), nl = model.nlambda();
  ModelData data = model.CreateData();
  JacobianBlocks b;
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(nl, -3.0, 5.0);
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(nq, 0.5, -0.7);
  FillJacobianBlocks(model, model.InitialPositions(), v, lambda, Eigen::Vector2d(1.0, -2.0),
                     nullptr, &data, &b);
  BlockSparseAssembler back({nq, nq, nl}, {nq, nq, nl});
  back.AddDiagonal(0, 0, &b.mass, 1.0, 0);
  back.AddSparse(0, 0, &b.f_v, 1.0, /*transpose=*/true);
  back.AddIdentity(0, 1, -1.0);
  back.AddSparse(1, 0, &b.K, 1.0, /*transpose=*/true);
  back.AddIdentity(1, 1, 1.0, 0);
  back.AddSparse(1, 2, &b.phi_q, 1.0, /*transpose=*/true);
  back.AddSparse(2, 0, &b.phi_q);
  back.BuildPattern();
  const double c = 12.0;
  const Eigen::MatrixXd m(back.ToEigen(&c));

  const Eigen::MatrixXd g(b.phi_q), k(b.K), fv(b.f_v);
  // K = -(Phi_q^T lambda)_q - f_q, from the model's own blocks.
  EXPECT_LT(
      (k + Eigen::MatrixXd(data.phiT_lambda_q) + Eigen::MatrixXd(data.f_q)).cwiseAbs().maxCoeff(),
      1e-15);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(2 * nq + nl, 2 * nq + nl);
  expected.block(0, 0, nq, nq) = Eigen::MatrixXd(c * b.mass.asDiagonal()) + fv.transpose();
  expected.block(0, nq, nq, nq) = -Eigen::MatrixXd::Identity(nq, nq);
  expected.block(nq, 0, nq, nq) = k.transpose();
  expected.block(nq, nq, nq, nq) = c * Eigen::MatrixXd::Identity(nq, nq);
  expected.block(nq, 2 * nq, nq, nl) = g.transpose();
  expected.block(2 * nq, 0, nl, nq) = g;
  EXPECT_LT((m - expected).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace dae
