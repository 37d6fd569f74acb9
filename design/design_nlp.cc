#include "design/design_nlp.h"

#include "common/input_error.h"

namespace design {

MechanismDesignNlp::MechanismDesignNlp(const DesignProblem& problem) : problem_(problem) {
  const int points = static_cast<int>(problem.grid.alphas.size());
  for (size_t c = 0; c < problem.constraints.size(); ++c) {
    const DesignConstraint& dc = problem.constraints[c];
    if (dc.functional.kind() == FunctionalKind::kGridPoint) {
      for (int j = 0; j < points; ++j) {
        info_.push_back({dc.functional.name() + "[" + std::to_string(j) + "]", dc.equality,
                         static_cast<int>(c), j});
        rows_.push_back({static_cast<int>(c), j});
      }
    } else {
      info_.push_back({dc.functional.name(), dc.equality, -1, -1});
      rows_.push_back({static_cast<int>(c), -1});
    }
  }
}

bool MechanismDesignNlp::Evaluate(const Eigen::VectorXd& b, double* cost, Eigen::VectorXd* values,
                                  std::string* why) {
  ++analyses_;
  std::unique_ptr<DesignEvaluation> e;
  try {
    e = std::make_unique<DesignEvaluation>(problem_.mechanism, problem_.grid, b, problem_.analysis,
                                           q_start_);
  } catch (const AssemblyError& error) {
    *why = error.what();
    return false;
  } catch (const common::InputError& error) {  // e.g. a trial design with a non-positive mass
    *why = error.what();
    return false;
  }
  *cost = e->Value(problem_.cost);
  values->resize(rows_.size());
  std::vector<Eigen::VectorXd> point_values(problem_.constraints.size());
  for (size_t r = 0; r < rows_.size(); ++r) {
    const Functional& f = problem_.constraints[rows_[r].functional].functional;
    if (rows_[r].grid_index < 0) {
      (*values)[r] = e->Value(f);
    } else {
      Eigen::VectorXd& v = point_values[rows_[r].functional];
      if (v.size() == 0) v = e->PointValues(f);
      (*values)[r] = v[rows_[r].grid_index];
    }
  }
  if (last_) adjoint_solves_ += last_->adjoint_solves();
  last_ = std::move(e);
  q_start_ = last_->analysis().points[0].q;
  return true;
}

void MechanismDesignNlp::Gradients(const std::vector<int>& which, Eigen::VectorXd* cost_gradient,
                                   Eigen::MatrixXd* jacobian) {
  *cost_gradient = last_->Gradient(problem_.cost);
  jacobian->resize(which.size(), num_variables());
  for (size_t i = 0; i < which.size(); ++i) {
    const Row& row = rows_[which[i]];
    const Functional& f = problem_.constraints[row.functional].functional;
    jacobian->row(i) = (row.grid_index < 0 ? last_->Gradient(f)
                                           : last_->PointGradient(f, row.grid_index))
                           .transpose();
  }
}

}  // namespace design
