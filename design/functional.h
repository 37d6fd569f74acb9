// Functionals of a driven mechanism's design (docs/mechanism-design.md §1.4):
//
//   grid point   psi_j = h(U_j, b, alpha_j) at every grid point j (a parametric constraint is
//                imposed on the grid: one scalar per grid point);
//   integral     psi = g(I, b), I = sum_j w_j h(U_j, b, alpha_j) (quadrature weights of the grid:
//                an RMS value is g = sqrt(I / range));
//   design       psi = g(b) of the design alone.
// An integral may carry its own weights instead of the quadrature's (a weighted sum of grid values).
//
// h and g are generic callables templated on the scalar (double and Dual): their derivatives with
// respect to U = (q, q', q'', lambda) and b come from dual numbers, exactly.
#pragma once

#include <functional>
#include <string>

#include "design/mechanism.h"
#include "design/state_equations.h"

namespace design {

// What a point function sees at one grid point.
template <class T>
struct PointArgs {
  const MechanismData<T>& data;
  const Vector<T>& q;
  const Vector<T>& v;
  const Vector<T>& a;
  const Vector<T>& lambda;
  const Vector<T>& b;
  double alpha;

  // Motion of the named point of the data (throws std::out_of_range for an unknown name).
  PointMotion<T> Point(const std::string& name) const {
    const int k = data.FindPoint(name);
    if (k < 0) throw std::out_of_range("no point '" + name + "'");
    const auto& p = data.points[k];
    return MovePoint<T>(p.body, p.s, q, v, a);
  }
  // The multipliers (fx, fy) of the named joint: the force of its body j on its body i.
  Vec2<T> JointForce(const std::string& name) const {
    const int k = data.FindJoint(name);
    if (k < 0) throw std::out_of_range("no joint '" + name + "'");
    return lambda.template segment<2>(2 * k);
  }
};

enum class FunctionalKind { kGridPoint, kIntegral, kDesign };

class Functional {
 public:
  using PointFn = std::function<double(const PointArgs<double>&)>;
  using PointFnDual = std::function<Dual(const PointArgs<Dual>&)>;
  using OuterFn = std::function<double(double, const Eigen::VectorXd&)>;
  using OuterFnDual = std::function<Dual(const Dual&, const Vector<Dual>&)>;
  using DesignFn = std::function<double(const Eigen::VectorXd&)>;
  using DesignFnDual = std::function<Dual(const Vector<Dual>&)>;

  template <class H>
  static Functional GridPoint(std::string name, H h) {
    Functional f(std::move(name), FunctionalKind::kGridPoint);
    f.SetPoint(h);
    return f;
  }
  // g(I, b) of I = the quadrature of h over the grid.
  template <class H, class G>
  static Functional Integral(std::string name, H h, G g) {
    Functional f(std::move(name), FunctionalKind::kIntegral);
    f.SetPoint(h);
    f.outer_ = [g](double i, const Eigen::VectorXd& b) { return g(i, b); };
    f.outer_dual_ = [g](const Dual& i, const Vector<Dual>& b) { return g(i, b); };
    return f;
  }
  // g(S, b) of the weighted sum S = sum_j c_j h(U_j, b, alpha_j) with weights c given per grid
  // point (e.g. x_P at the last grid point minus x_P at the first).
  template <class H, class G>
  static Functional WeightedSum(std::string name, Eigen::VectorXd weights, H h, G g) {
    Functional f = Integral(std::move(name), h, g);
    f.weights_ = std::move(weights);
    return f;
  }
  template <class G>
  static Functional Design(std::string name, G g) {
    Functional f(std::move(name), FunctionalKind::kDesign);
    f.design_ = [g](const Eigen::VectorXd& b) { return g(b); };
    f.design_dual_ = [g](const Vector<Dual>& b) { return g(b); };
    return f;
  }

  const std::string& name() const { return name_; }
  FunctionalKind kind() const { return kind_; }
  const PointFn& point() const { return point_; }
  const PointFnDual& point_dual() const { return point_dual_; }
  const OuterFn& outer() const { return outer_; }
  const OuterFnDual& outer_dual() const { return outer_dual_; }
  const DesignFn& design() const { return design_; }
  // The weights of a weighted sum; empty: the grid's quadrature weights.
  const Eigen::VectorXd& weights() const { return weights_; }
  const DesignFnDual& design_dual() const { return design_dual_; }

 private:
  Functional(std::string name, FunctionalKind kind) : name_(std::move(name)), kind_(kind) {}
  template <class H>
  void SetPoint(H h) {
    point_ = [h](const PointArgs<double>& x) { return h(x); };
    point_dual_ = [h](const PointArgs<Dual>& x) { return h(x); };
  }

  std::string name_;
  FunctionalKind kind_;
  PointFn point_;
  PointFnDual point_dual_;
  OuterFn outer_;
  OuterFnDual outer_dual_;
  DesignFn design_;
  DesignFnDual design_dual_;
  Eigen::VectorXd weights_;
};

}  // namespace design
