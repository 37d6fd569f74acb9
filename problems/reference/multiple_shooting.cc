#include "problems/reference/multiple_shooting.h"

#include <chrono>
#include <cstdio>

#include <Eigen/LU>

namespace problems {
namespace {

struct Evaluation {
  bool ok = false;
  Eigen::VectorXd residual;  // size 2 nx K
  Eigen::VectorXd scale;     // 1 + |value compared against|
  Eigen::MatrixXd jacobian;  // only with sensitivities
  double max_scaled = 0.0;
  double max_abs = 0.0;
};

Evaluation Evaluate(const PontryaginSystem& sys, PontryaginIntegrator* integ,
                    const Eigen::VectorXd& x0, double tf, const Eigen::MatrixXd& s,
                    bool with_jacobian) {
  const int nx = sys.nx(), ny = 2 * nx, k_int = static_cast<int>(s.cols());
  const int nunk = ny * k_int;
  Evaluation ev;
  ev.residual.resize(nunk);
  ev.scale.resize(nunk);
  if (with_jacobian) ev.jacobian.setZero(nunk, nunk);

  ev.residual.head(nx) = s.col(0).head(nx) - x0;
  ev.scale.head(nx) = 1.0 + x0.array().abs();
  if (with_jacobian) ev.jacobian.topLeftCorner(nx, nx).setIdentity();

  Eigen::VectorXd y1;
  Eigen::MatrixXd phi;
  for (int k = 0; k < k_int; ++k) {
    const double t0 = tf * k / k_int, t1 = tf * (k + 1) / k_int;
    if (!integ->Integrate(t0, t1, s.col(k), &y1, with_jacobian ? &phi : nullptr, nullptr))
      return ev;
    const int row = nx + ny * k;
    if (k + 1 < k_int) {
      ev.residual.segment(row, ny) = y1 - s.col(k + 1);
      ev.scale.segment(row, ny) = 1.0 + s.col(k + 1).array().abs();
      if (with_jacobian) {
        ev.jacobian.block(row, ny * k, ny, ny) = phi;
        ev.jacobian.block(row, ny * (k + 1), ny, ny) = -Eigen::MatrixXd::Identity(ny, ny);
      }
    } else {
      Eigen::VectorXd grad;
      Eigen::MatrixXd hess;
      sys.Terminal(y1.head(nx), &grad, with_jacobian ? &hess : nullptr);
      ev.residual.segment(row, nx) = y1.tail(nx) - grad;
      ev.scale.segment(row, nx) = 1.0 + grad.array().abs();
      if (with_jacobian) {
        Eigen::MatrixXd d(nx, ny);
        d << -hess, Eigen::MatrixXd::Identity(nx, nx);
        ev.jacobian.block(row, ny * k, nx, ny) = d * phi;
      }
    }
  }
  ev.ok = ev.residual.allFinite();
  if (ev.ok) {
    ev.max_scaled = (ev.residual.array().abs() / ev.scale.array()).maxCoeff();
    ev.max_abs = ev.residual.lpNorm<Eigen::Infinity>();
  }
  return ev;
}

}  // namespace

ShootingResult SolveMultipleShooting(const PontryaginSystem& system,
                                     PontryaginIntegrator* integrator, const Eigen::VectorXd& x0,
                                     double tf, const Eigen::MatrixXd& nodes_guess,
                                     const ShootingOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  ShootingResult result;
  Eigen::MatrixXd s = nodes_guess;
  const Eigen::Index nunk = s.size();
  Evaluation ev = Evaluate(system, integrator, x0, tf, s, true);
  if (!ev.ok) {
    result.message = "integration failed at the initial guess";
    result.nodes = s;
    return result;
  }
  int stalled = 0;
  for (int it = 0;; ++it) {
    result.iterations = it;
    if (ev.max_scaled <= options.residual_tol) {
      result.converged = true;
      result.message = "converged";
      break;
    }
    if (it >= options.max_iterations) {
      result.message = "maximum Newton iterations reached";
      break;
    }
    const Eigen::VectorXd delta = -ev.jacobian.partialPivLu().solve(ev.residual);
    if (!delta.allFinite()) {
      result.message = "singular shooting Jacobian";
      break;
    }
    const double merit = ev.residual.squaredNorm();
    double alpha = 1.0;
    Evaluation trial;
    bool accepted = false;
    while (alpha >= options.min_step) {
      Eigen::MatrixXd s_trial = s;
      Eigen::Map<Eigen::VectorXd>(s_trial.data(), nunk) += alpha * delta;
      trial = Evaluate(system, integrator, x0, tf, s_trial, true);
      if (trial.ok && trial.residual.squaredNorm() <= (1.0 - 1e-4 * alpha) * merit) {
        s = s_trial;
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    ShootingIteration rec;
    rec.iteration = it;
    rec.residual = ev.max_scaled;
    rec.step = accepted ? alpha : 0.0;
    rec.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    result.log.push_back(rec);
    if (options.verbose)
      std::printf("  newton %3d  residual %10.3e  step %8.5f  %8.3f s\n", it, rec.residual,
                  rec.step, rec.seconds);
    if (!accepted) {
      result.message = "line search failed (no decrease of |R| down to step " +
                       std::to_string(options.min_step) + ")";
      break;
    }
    // A run of heavily damped steps means the guess is outside Newton's reach (a fold of the
    // continuation, or the wrong basin): give up early so the caller can take a smaller step.
    stalled = alpha < options.stall_step ? stalled + 1 : 0;
    if (stalled >= options.stall_iterations) {
      result.message = "stalled (" + std::to_string(stalled) + " steps damped below " +
                       std::to_string(options.stall_step) + ")";
      ev = std::move(trial);
      break;
    }
    ev = std::move(trial);
  }
  result.nodes = s;
  result.residual = ev.max_scaled;
  result.residual_abs = ev.max_abs;
  return result;
}

}  // namespace problems
