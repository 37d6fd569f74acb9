// Control parameterisation on a uniform grid t0 = t_0 < t_1 < ... < t_N = tf
// (docs/design.md §3.3):
//
//     u(t) = sum_k c_k phi_k(t)
//
//  kPiecewiseConstant: phi_k is the indicator of interval k (k = 0..N-1); N coefficients per input.
//  kPiecewiseLinear:   phi_k is the hat function of node k (k = 0..N);   N+1 coefficients per input,
//                      c_k is the value of u at node t_k.
//  kCubicSpline:       phi_k is the uniform cubic B-spline on the knots t_{k-3} .. t_{k+1} (the
//                      grid extended by 3 steps on both sides), k = 0..N+2; N+3 coefficients per
//                      input. u is C2 on [t0, tf]; on interval k (s = (t - t_k) / h) the active
//                      functions k..k+3 are (1-s)^3/6, (3s^3-6s^2+4)/6, (-3s^3+3s^2+3s+1)/6,
//                      s^3/6. c_k is not a value of u (u(t_k) = (c_k + 4 c_{k+1} + c_{k+2}) / 6).
//
// Coefficient layout (both kinds): c[k * nu + j] is coefficient k of input j.
// Every interior node t_1..t_{N-1} is a breakpoint of the ControlFunction: by default the
// forward and the adjoint integrations restart there and segment k of the integration is
// interval k; where u is continuous they may cross it instead (docs/design.md §2.3).
//
// Box bounds per input map to bounds per coefficient; for every kind they bound u(t) itself
// (u on an interval is a convex combination of its active coefficients: the B-splines are
// non-negative and sum to 1). For the cubic spline this is conservative: u can stay inside the
// box while a coefficient is outside it, so the bounded problem is slightly more restrictive.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/control_function.h"
#include "ocp/problem/cost_control.h"

namespace ocp {

enum class ControlKind { kPiecewiseConstant, kPiecewiseLinear, kCubicSpline };

// The most basis functions active on one interval (cubic spline).
constexpr int kMaxActiveBasis = 4;

// "piecewise_constant" | "piecewise_linear" | "cubic_spline"
const char* ControlKindName(ControlKind kind);
bool ParseControlKind(const std::string& name, ControlKind* kind);  // also "pwc" | "pwl" | "spline"

// What a problem file says about the control (Problem::control).
struct ControlSettings {
  ControlKind kind = ControlKind::kPiecewiseLinear;
  int intervals = 100;  // N, uniform grid on [t0, tf]
  // Initial guess: a constant value per input (size nu; empty means 0) ...
  Eigen::VectorXd initial_value;
  // ... or, when non-empty, the full coefficient vector (size num_parameters) which overrides it.
  Eigen::VectorXd initial_coefficients;
  // Box bounds per input (size nu each; empty means unbounded; -inf/+inf allowed).
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

class ControlParameterization {
 public:
  // Throws common::InputError when intervals < 1, nu < 1 or tf <= t0.
  ControlParameterization(ControlKind kind, int nu, double t0, double tf, int intervals);

  ControlKind kind() const { return kind_; }
  int nu() const { return nu_; }
  int intervals() const { return intervals_; }
  // Number of basis functions per input: N (constant), N + 1 (linear), N + 3 (cubic spline).
  int num_basis() const;
  int num_parameters() const { return num_basis() * nu_; }
  double t0() const { return t0_; }
  double tf() const { return tf_; }
  double step() const { return h_; }
  const std::vector<double>& nodes() const { return nodes_; }  // N + 1 grid points
  // Interior nodes t_1 .. t_{N-1}: the ControlFunction's breakpoints.
  std::vector<double> Breakpoints() const;
  // Interval containing t (t at a node belongs to the interval on its right; tf to the last).
  int IntervalOf(double t) const;

  int index(int basis, int input) const { return basis * nu_ + input; }

  // Basis functions that are non-zero on interval k: indices first_basis(k) ..
  // first_basis(k) + num_active() - 1 and their values at t (one-sided on the interval;
  // `values` holds num_active() <= kMaxActiveBasis entries).
  int num_active() const;
  int first_basis(int interval) const { return interval; }
  void BasisValues(double t, int interval, double* values) const;
  // Their time derivatives at t (one-sided on the interval).
  void BasisDerivatives(double t, int interval, double* values) const;

  // u(t) and du/dt on interval k (one-sided limits at its ends).
  void Eval(const Eigen::VectorXd& c, double t, int interval, Eigen::VectorXd* u,
            Eigen::VectorXd* u_dot) const;
  // u at the given times (nu x nt); at an interior node the right limit.
  Eigen::MatrixXd Sample(const Eigen::VectorXd& c, const std::vector<double>& times) const;

  // Coefficients from a function of time: interval midpoints (constant), node values (linear),
  // or (cubic spline) the spline that interpolates u at the N + 1 nodes and at t0 + h/3 and
  // tf - h/3 (N + 3 points satisfying Schoenberg-Whitney, so the interpolant is unique and
  // reproduces every spline of the space exactly: cubics, and a spline on a grid that the
  // target grid refines, which makes the mesh-continuation prolongation exact).
  Eigen::VectorXd Interpolate(const dae::FunctionControl::Fn& u) const;
  // A constant value per input.
  Eigen::VectorXd Constant(const Eigen::VectorXd& value) const;
  // Per-coefficient bounds from per-input bounds (empty -> -inf / +inf).
  Eigen::VectorXd ExpandBounds(const Eigen::VectorXd& per_input, double fill) const;

  // Gram matrix of the basis, G_kl = integral phi_k phi_l dt (the same for every input):
  // constant: h I; linear: h/6 tridiag(1, 4, 1) with 2 in the corners; cubic spline: 7
  // diagonals, assembled from the 4 x 4 element matrix h int_0^1 b_a b_b ds, inverted by a band
  // Cholesky factor computed once in the constructor.
  Eigen::VectorXd ApplyGram(const Eigen::VectorXd& c) const;
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& b) const;

 private:
  ControlKind kind_;
  int nu_, intervals_;
  double t0_, tf_, h_;
  std::vector<double> nodes_;
  // Cubic spline only: the lower band Cholesky factor of the Gram matrix of one input,
  // L(i, i - d) = chol_[4 i + d], d = 0..3.
  std::vector<double> chol_;
};

// The parameterised control as a dae::ControlFunction for the integrators. Holds a copy of c.
class ParameterizedControl : public CostControl {
 public:
  // p must outlive the control (it is kept by reference); a temporary is refused at compile time.
  ParameterizedControl(const ControlParameterization& p, Eigen::VectorXd c)
      : p_(p), c_(std::move(c)) {}
  ParameterizedControl(ControlParameterization&&, Eigen::VectorXd) = delete;
  int nu() const override { return p_.nu(); }
  std::vector<double> Breakpoints() const override { return p_.Breakpoints(); }
  // Piecewise linear: u is continuous at every node (only du/dt jumps); cubic spline: u, du/dt
  // and d2u/dt2 are continuous (only the third derivative jumps).
  bool IsContinuousAt(int) const override { return p_.kind() != ControlKind::kPiecewiseConstant; }
  void Eval(double t, int segment, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    p_.Eval(c_, t, segment, u, u_dot);
  }
  const Eigen::VectorXd& coefficients() const { return c_; }
  // The coefficient blocks: column k is c_k (c[k * nu .. k * nu + nu - 1]).
  Eigen::MatrixXd RepresentativeInputs() const override {
    return Eigen::Map<const Eigen::MatrixXd>(c_.data(), p_.nu(), p_.num_basis());
  }

 private:
  const ControlParameterization& p_;
  Eigen::VectorXd c_;
};

}  // namespace ocp
