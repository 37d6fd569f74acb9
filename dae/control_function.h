// A control input signal u(t) for the forward and adjoint integrations. Interior breakpoints
// (where u or du/dt jumps) split [t0, tf] into segments; both integrations restart there, so no
// BDF step straddles a kink or a jump. On segment k the signal is evaluated from the smooth piece
// active on that segment, also at the segment's end points (one-sided limits).
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

namespace dae {

class ControlFunction {
 public:
  virtual ~ControlFunction() = default;
  virtual int nu() const = 0;
  // Times strictly inside (t0, tf), increasing, where u or du/dt jumps.
  virtual std::vector<double> Breakpoints() const { return {}; }
  // Whether u itself is continuous at Breakpoints()[breakpoint_index] (only du/dt jumps, as at
  // the nodes of a piecewise-linear control). The forward integrator may then integrate across
  // it without a restart (IntegratorOptions::restart_at_continuous_breakpoints = false).
  // Default false: a jump, always a restart.
  virtual bool IsContinuousAt(int breakpoint_index) const { return false; }
  // u (and du/dt when u_dot is non-null) at t on segment `segment`: the smooth piece between
  // breakpoints segment - 1 and segment (piece 0 starts at t0), whatever the integrator's own
  // segments are.
  virtual void Eval(double t, int segment, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const = 0;
};

// A smooth signal given by functions of t (tests, simulations): no breakpoints.
class FunctionControl : public ControlFunction {
 public:
  using Fn = std::function<Eigen::VectorXd(double)>;
  FunctionControl(int nu, Fn u, Fn u_dot) : nu_(nu), u_(std::move(u)), u_dot_(std::move(u_dot)) {}
  // Zero control.
  explicit FunctionControl(int nu)
      : FunctionControl(nu, [nu](double) { return Eigen::VectorXd::Zero(nu); },
                        [nu](double) { return Eigen::VectorXd::Zero(nu); }) {}
  int nu() const override { return nu_; }
  void Eval(double t, int, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    *u = u_(t);
    if (u_dot) *u_dot = u_dot_(t);
  }

 private:
  int nu_;
  Fn u_, u_dot_;
};

}  // namespace dae
