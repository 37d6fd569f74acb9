// A DesignProblem as a ConstrainedProblem: each grid-point functional becomes one constraint per
// grid point (a parametric group), every other functional one constraint. Each Evaluate is one
// analysis over the grid; Gradients runs one adjoint solve per grid-point constraint asked for and
// one per grid point for an integral. The first grid point's assembly of the last successful
// design starts the next design's Newton, so the optimisation stays on the start design's
// assembly branch.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "optim/constrained_problem.h"
#include "design/design_problem.h"

namespace design {

class MechanismDesignNlp : public optim::ConstrainedProblem {
 public:
  explicit MechanismDesignNlp(const DesignProblem& problem);

  int num_variables() const override { return problem_.num_variables(); }
  const std::vector<optim::ConstraintInfo>& constraints() const override { return info_; }
  Eigen::VectorXd start() const override { return problem_.start; }
  Eigen::VectorXd lower() const override { return problem_.lower; }
  Eigen::VectorXd upper() const override { return problem_.upper; }
  std::vector<std::string> variable_names() const override { return problem_.variable_names; }
  bool Evaluate(const Eigen::VectorXd& b, double* cost, Eigen::VectorXd* values,
                std::string* why) override;
  void Gradients(const std::vector<int>& which, Eigen::VectorXd* cost_gradient,
                 Eigen::MatrixXd* jacobian) override;
  int analyses() const override { return analyses_; }
  int adjoint_solves() const override { return adjoint_solves_ + (last_ ? last_->adjoint_solves() : 0); }

  // The evaluation of the last successful Evaluate (nullptr before).
  const DesignEvaluation* last() const { return last_.get(); }

 private:
  struct Row {
    int functional = 0;  // index into problem_.constraints
    int grid_index = -1;
  };
  DesignProblem problem_;
  std::vector<optim::ConstraintInfo> info_;
  std::vector<Row> rows_;
  std::unique_ptr<DesignEvaluation> last_;
  Eigen::VectorXd q_start_;
  int analyses_ = 0, adjoint_solves_ = 0;
};

}  // namespace design
