#include "dae/model_tangent.h"

#include <string>

#include <Eigen/Dense>

#include "common/input_error.h"

namespace dae {

namespace {

Eigen::VectorXd Gather(const std::vector<int>& bodies, const Eigen::VectorXd& x) {
  Eigen::VectorXd local(3 * bodies.size());
  for (size_t b = 0; b < bodies.size(); ++b) local.segment<3>(3 * b) = x.segment<3>(3 * bodies[b]);
  return local;
}

void CheckTangentSizes(const DescriptorModel& model, const ModelTangent& t) {
  bool ok = t.mass_diagonal.size() == model.nq() &&
            static_cast<int>(t.constraints.size()) == model.num_constraints() &&
            static_cast<int>(t.forces.size()) == model.num_force_elements();
  for (int k = 0; ok && k < model.num_constraints(); ++k)
    ok = t.constraints[k].size() == model.constraint(k).num_numbers();
  for (int k = 0; ok && k < model.num_force_elements(); ++k)
    ok = t.forces[k].size() == model.force_element(k).num_numbers();
  if (!ok) throw common::InputError("model tangent", "its sizes do not match the model");
}

// Rows of `rows` and columns of `cols` of a dense matrix.
Eigen::MatrixXd Block(const Eigen::MatrixXd& a, const std::vector<int>& rows,
                      const std::vector<int>& cols) {
  Eigen::MatrixXd out(rows.size(), cols.size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < cols.size(); ++j) out(i, j) = a(rows[i], cols[j]);
  return out;
}

Eigen::VectorXd Entries(const Eigen::VectorXd& x, const std::vector<int>& idx) {
  Eigen::VectorXd out(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) out[i] = x[idx[i]];
  return out;
}

std::vector<int> Complement(int n, const std::vector<int>& held) {
  std::vector<bool> is_held(n, false);
  for (int i : held) is_held[i] = true;
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (!is_held[i]) free.push_back(i);
  return free;
}

// One projection differentiated: unknowns (dx_F, dnu) of
//   (M_F - H_FF) dx_F - G_F^T dnu = rhs1,   G_F dx_F = rhs2;
// returns dx with the held entries dx_H = dx_raw_H.
Eigen::VectorXd SolveProjectionTangent(const Eigen::MatrixXd& mh, const Eigen::MatrixXd& g,
                                       const std::vector<int>& free, const std::vector<int>& held,
                                       const Eigen::VectorXd& rhs1, const Eigen::VectorXd& rhs2,
                                       const Eigen::VectorXd& dx_raw, const char* what) {
  const int nf = static_cast<int>(free.size()), nl = static_cast<int>(g.rows());
  std::vector<int> all_rows(nl);
  for (int i = 0; i < nl; ++i) all_rows[i] = i;
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nf + nl, nf + nl);
  kkt.topLeftCorner(nf, nf) = Block(mh, free, free);
  const Eigen::MatrixXd gf = Block(g, all_rows, free);
  kkt.topRightCorner(nf, nl) = -gf.transpose();
  kkt.bottomLeftCorner(nl, nf) = gf;
  Eigen::VectorXd rhs(nf + nl);
  rhs << rhs1, rhs2;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
  if (!lu.isInvertible())
    throw common::InputError("initial state", std::string("the ") + what +
                                                  " projection cannot be differentiated: its "
                                                  "linearisation is singular");
  const Eigen::VectorXd sol = lu.solve(rhs);
  Eigen::VectorXd dx = dx_raw;
  for (int i = 0; i < nf; ++i) dx[free[i]] = sol[i];
  (void)held;
  return dx;
}

}  // namespace

ModelTangent ZeroTangent(const DescriptorModel& model) {
  ModelTangent t;
  t.mass_diagonal = Eigen::VectorXd::Zero(model.nq());
  for (int k = 0; k < model.num_constraints(); ++k)
    t.constraints.push_back(Eigen::VectorXd::Zero(model.constraint(k).num_numbers()));
  for (int k = 0; k < model.num_force_elements(); ++k)
    t.forces.push_back(Eigen::VectorXd::Zero(model.force_element(k).num_numbers()));
  return t;
}

void ConstraintTangent(const DescriptorModel& model, const ModelTangent& tangent,
                       const Eigen::VectorXd& q, Eigen::VectorXd* dphi, Eigen::MatrixXd* dG) {
  CheckTangentSizes(model, tangent);
  dphi->setZero(model.nlambda());
  dG->setZero(model.nlambda(), model.nq());
  Eigen::VectorXd lphi;
  Eigen::MatrixXd ljac;
  for (int k = 0; k < model.num_constraints(); ++k) {
    const Constraint& c = model.constraint(k);
    if (c.num_numbers() == 0 || tangent.constraints[k].isZero(0.0)) continue;
    const std::vector<int> bodies = c.bodies();
    c.CalcNumberTangent(Gather(bodies, q), tangent.constraints[k], &lphi, &ljac);
    const int row = model.constraint_offset(k);
    dphi->segment(row, c.size()) += lphi;
    for (size_t b = 0; b < bodies.size(); ++b)
      dG->block(row, 3 * bodies[b], c.size(), 3) += ljac.middleCols(3 * b, 3);
  }
}

Eigen::VectorXd ForceTangent(const DescriptorModel& model, const ModelTangent& tangent,
                             const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  CheckTangentSizes(model, tangent);
  const Eigen::VectorXd& m = model.mass_diagonal();
  const Eigen::Vector2d& g = model.gravity();
  Eigen::VectorXd df = Eigen::VectorXd::Zero(model.nq());
  for (int b = 0; b < model.num_bodies(); ++b)
    df.segment<2>(3 * b) = tangent.mass_diagonal[3 * b] * g + m[3 * b] * tangent.gravity;
  Eigen::VectorXd lf;
  for (int k = 0; k < model.num_force_elements(); ++k) {
    const ForceElement& f = model.force_element(k);
    if (f.num_numbers() == 0 || tangent.forces[k].isZero(0.0)) continue;
    const std::vector<int> bodies = f.bodies();
    f.CalcNumberTangent(Gather(bodies, q), Gather(bodies, v), tangent.forces[k], &lf);
    for (size_t b = 0; b < bodies.size(); ++b) df.segment<3>(3 * bodies[b]) += lf.segment<3>(3 * b);
  }
  return df;
}

Eigen::VectorXd ResidualTangent(const DescriptorModel& model, const ModelTangent& tangent,
                                const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& accel, const Eigen::VectorXd& lambda,
                                const Eigen::VectorXd* mu) {
  const int nq = model.nq(), nl = model.nlambda();
  Eigen::VectorXd dphi;
  Eigen::MatrixXd dG;
  ConstraintTangent(model, tangent, q, &dphi, &dG);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(mu ? 2 * nq + 2 * nl : 2 * nq + nl);
  if (mu) out.segment(0, nq) = dG.transpose() * *mu;
  out.segment(nq, nq) = tangent.mass_diagonal.cwiseProduct(accel) - dG.transpose() * lambda -
                        ForceTangent(model, tangent, q, v);
  out.segment(2 * nq, nl) = dphi;
  if (mu) out.segment(2 * nq + nl, nl) = dG * v;
  return out;
}

void ConsistentStateTangent(const DescriptorModel& model, const ModelTangent& tangent,
                            const ConsistentState& x0, const Eigen::VectorXd& q_raw,
                            const Eigen::VectorXd& v_raw, const Eigen::VectorXd& dq_raw,
                            const Eigen::VectorXd& dv_raw, const std::vector<int>& held_q,
                            const std::vector<int>& held_v, Eigen::VectorXd* dq,
                            Eigen::VectorXd* dv) {
  const int nq = model.nq(), nl = model.nlambda();
  const Eigen::VectorXd& m = model.mass_diagonal();
  const Eigen::VectorXd& dm = tangent.mass_diagonal;
  ModelData data = model.CreateData();
  model.CalcDerivatives(x0.q, x0.v, Eigen::VectorXd::Zero(nl), Eigen::VectorXd::Zero(model.nu()),
                        &data);
  const Eigen::MatrixXd G(data.phi_q), Gv(data.phi_q_v_q);
  Eigen::VectorXd dphi;
  Eigen::MatrixXd dG;
  ConstraintTangent(model, tangent, x0.q, &dphi, &dG);
  // The projection's multiplier from M_F (x_F - x_raw_F) = G_F^T nu (zero where it did not move).
  auto multiplier = [&](const std::vector<int>& free, const Eigen::VectorXd& dx) {
    if (nl == 0) return Eigen::VectorXd(Eigen::VectorXd::Zero(0));
    std::vector<int> rows(nl);
    for (int i = 0; i < nl; ++i) rows[i] = i;
    const Eigen::MatrixXd gf = Block(G, rows, free);
    const Eigen::VectorXd r = Entries(m, free).cwiseProduct(Entries(dx, free));
    return Eigen::VectorXd((gf * gf.transpose()).ldlt().solve(gf * r));
  };
  auto curvature = [&](const Eigen::VectorXd& w) {
    SparseMatrix h;
    model.PhiTransposeTimesQ(x0.q, w, &data, &h);
    return Eigen::MatrixXd(h);
  };
  const Eigen::MatrixXd mdiag = m.asDiagonal();

  // Positions.
  const std::vector<int> free_q = Complement(nq, held_q);
  const Eigen::VectorXd nu = multiplier(free_q, x0.q - q_raw);
  const Eigen::MatrixXd H = nl ? curvature(nu) : Eigen::MatrixXd::Zero(nq, nq);
  Eigen::VectorXd dq_held = Eigen::VectorXd::Zero(nq);
  for (int i : held_q) dq_held[i] = dq_raw[i];
  const Eigen::VectorXd full1 = -dm.cwiseProduct(x0.q - q_raw) + m.cwiseProduct(dq_raw) +
                                H * dq_held + dG.transpose() * nu;
  *dq = SolveProjectionTangent(mdiag - H, G, free_q, held_q, Entries(full1, free_q),
                               -(G * dq_held) - dphi, dq_raw, "position");

  // Velocities, at the moved positions.
  const std::vector<int> free_v = Complement(nq, held_v);
  const Eigen::VectorXd nu_v = multiplier(free_v, x0.v - v_raw);
  const Eigen::MatrixXd Hv = nl ? curvature(nu_v) : Eigen::MatrixXd::Zero(nq, nq);
  Eigen::VectorXd dv_held = Eigen::VectorXd::Zero(nq);
  for (int i : held_v) dv_held[i] = dv_raw[i];
  const Eigen::VectorXd full2 = -dm.cwiseProduct(x0.v - v_raw) + m.cwiseProduct(dv_raw) +
                                Hv * *dq + dG.transpose() * nu_v;
  *dv = SolveProjectionTangent(mdiag, G, free_v, held_v, Entries(full2, free_v),
                               -(G * dv_held) - Gv * *dq - dG * x0.v, dv_raw, "velocity");
}

}  // namespace dae
