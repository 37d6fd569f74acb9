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
  // u (and du/dt when u_dot is non-null) at t on segment `segment`.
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
