#include "dae/descriptor_model.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <unordered_set>

#include <Eigen/QR>

#include "common/input_error.h"

namespace dae {

namespace {

std::string BodyWhere(const std::string& name) { return "body '" + name + "'"; }
std::string JointWhere(const std::string& name) { return "joint '" + name + "'"; }
std::string ForceWhere(const std::string& name) { return "force '" + name + "'"; }
std::string InputWhere(const std::string& name) { return "input '" + name + "'"; }

std::string Str(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// Pivot threshold of the rank test, relative to the largest pivot. Configurations this close to a
// singular one are treated as singular: the Newton matrices would be hopeless there anyway.
constexpr double kRankThreshold = 1e-10;

// Position of entry (r, c) in the value array of a compressed column-major matrix.
int Slot(const SparseMatrix& a, int r, int c) {
  const int* inner = a.innerIndexPtr();
  const int* begin = inner + a.outerIndexPtr()[c];
  const int* end = inner + a.outerIndexPtr()[c + 1];
  const int* it = std::lower_bound(begin, end, r);
  if (it == end || *it != r) throw std::logic_error("DescriptorModel: entry outside the pattern");
  return static_cast<int>(it - inner);
}

SparseMatrix PatternFromTriplets(int rows, int cols,
                                 const std::vector<Eigen::Triplet<double, int>>& triplets) {
  SparseMatrix a(rows, cols);
  a.setFromTriplets(triplets.begin(), triplets.end());
  a.makeCompressed();
  std::fill(a.valuePtr(), a.valuePtr() + a.nonZeros(), 0.0);
  return a;
}

template <typename Vector>
void Gather(const std::vector<int>& bodies, const Vector& x, Eigen::VectorXd* local) {
  for (size_t b = 0; b < bodies.size(); ++b)
    local->segment<3>(3 * b) = x.template segment<3>(3 * bodies[b]);
}

template <typename Vector>
void CheckSize(const char* what, const Vector& x, int expected) {
  if (x.size() != expected) {
    throw common::InputError("DescriptorModel", std::string(what) + " has size " +
                                            std::to_string(x.size()) + ", expected " +
                                            std::to_string(expected));
  }
}

}  // namespace

struct DescriptorModel::Impl {
  std::vector<Body> bodies;
  std::vector<std::unique_ptr<Constraint>> constraints;
  std::vector<std::unique_ptr<ForceElement>> forces;
  std::vector<Input> inputs;
  Eigen::Vector2d gravity{0.0, -9.81};
  bool finalized = false;

  // Fixed at Finalize():
  std::vector<std::vector<int>> constraint_bodies, force_bodies;
  std::vector<int> offsets;
  int nlambda = 0;
  Eigen::VectorXd mass_diagonal;
  SparseMatrix input_matrix;
  SparseMatrix phi_q_pattern;          // also the pattern of phi_q_v_q
  SparseMatrix phiT_lambda_q_pattern;  // nq x nq
  SparseMatrix f_q_pattern;            // also the pattern of f_v
  // slots[k][c * m + r]: value index of local entry (r, c) of element k's block (column-major).
  std::vector<std::vector<int>> jac_slots, hess_slots, force_slots;

  int nq() const { return 3 * static_cast<int>(bodies.size()); }
  void RequireFinalized(const char* what) const {
    if (!finalized) {
      throw common::InputError("DescriptorModel", std::string(what) + " needs Finalize() first");
    }
  }
  void RequireBuilding(const char* what) const {
    if (finalized) {
      throw common::InputError("DescriptorModel", std::string(what) + " after Finalize()");
    }
  }
  void Validate() const;
  void CheckElementOutputs() const;
  void CheckRank() const;
  void BuildPatterns();
  void CheckData(const ModelData& data) const;
  void EvalConstraints(const Eigen::VectorXd& q, const Eigen::VectorXd* v, ModelData* data) const;
  // f = gravity + B u + force elements (force elements' d_dq, d_dv too).
  template <typename Vector>
  void EvalForces(const Vector& q, const Vector& v, const Eigen::VectorXd& u, ModelData* data) const;
  void AddHessians(const Eigen::VectorXd& w, ModelData* data, SparseMatrix* out) const;
};

DescriptorModel::DescriptorModel() : impl_(std::make_unique<Impl>()) {}
DescriptorModel::~DescriptorModel() = default;
DescriptorModel::DescriptorModel(DescriptorModel&&) noexcept = default;
DescriptorModel& DescriptorModel::operator=(DescriptorModel&&) noexcept = default;

// ---------------------------------------------------------------------------------------------
// Building

int DescriptorModel::AddBody(const Body& body) {
  impl_->RequireBuilding("AddBody");
  impl_->bodies.push_back(body);
  return static_cast<int>(impl_->bodies.size()) - 1;
}

void DescriptorModel::AddConstraint(std::unique_ptr<Constraint> constraint) {
  impl_->RequireBuilding("AddConstraint");
  if (!constraint) throw common::InputError("DescriptorModel", "AddConstraint: null constraint");
  impl_->constraints.push_back(std::move(constraint));
}

void DescriptorModel::AddForceElement(std::unique_ptr<ForceElement> force) {
  impl_->RequireBuilding("AddForceElement");
  if (!force) throw common::InputError("DescriptorModel", "AddForceElement: null force element");
  impl_->forces.push_back(std::move(force));
}

int DescriptorModel::AddInput(const Input& input) {
  impl_->RequireBuilding("AddInput");
  impl_->inputs.push_back(input);
  return static_cast<int>(impl_->inputs.size()) - 1;
}

void DescriptorModel::SetGravity(const Eigen::Vector2d& g) {
  impl_->RequireBuilding("SetGravity");
  if (!g.allFinite()) throw common::InputError("model", "gravity must be finite");
  impl_->gravity = g;
}

// long: one check after another, each throwing common::InputError with the culprit's name;
// read top to bottom as the list of what a valid model is.
void DescriptorModel::Impl::Validate() const {
  if (bodies.empty()) throw common::InputError("model", "at least one body is needed");
  const int nb = static_cast<int>(bodies.size());

  std::unordered_set<std::string> names;
  for (int b = 0; b < nb; ++b) {
    const Body& body = bodies[b];
    if (body.name.empty()) throw common::InputError("body #" + std::to_string(b), "name is empty");
    if (!names.insert(body.name).second) {
      throw common::InputError(BodyWhere(body.name), "duplicate body name");
    }
    if (!std::isfinite(body.mass) || body.mass <= 0.0) {
      throw common::InputError(BodyWhere(body.name), "mass must be positive, got " + Str(body.mass));
    }
    if (!std::isfinite(body.inertia) || body.inertia <= 0.0) {
      throw common::InputError(BodyWhere(body.name),
                       "inertia must be positive, got " + Str(body.inertia));
    }
    if (!body.q0.allFinite() || !body.v0.allFinite()) {
      throw common::InputError(BodyWhere(body.name), "initial position and velocity must be finite");
    }
  }

  // Element body lists: valid, distinct indices, at least one body.
  auto check_bodies = [&](const std::string& where, const std::vector<int>& list) {
    if (list.empty()) throw common::InputError(where, "touches no body (both ends on the ground?)");
    std::set<int> seen;
    for (int b : list) {
      if (b < 0 || b >= nb) {
        throw common::InputError(where, "unknown body index " + std::to_string(b) + " (the model has " +
                                    std::to_string(nb) + " bodies)");
      }
      if (!seen.insert(b).second) {
        throw common::InputError(where, "connects body '" + bodies[b].name + "' to itself");
      }
    }
  };

  names.clear();
  int rows = 0;
  for (const auto& c : constraints) {
    const std::string where = JointWhere(c->name());
    if (c->name().empty()) throw common::InputError("joint #" + std::to_string(&c - &constraints[0]),
                                            "name is empty");
    if (!names.insert(c->name()).second) throw common::InputError(where, "duplicate joint name");
    check_bodies(where, c->bodies());
    if (c->size() <= 0) throw common::InputError(where, "has no equations");
    if (static_cast<int>(c->multiplier_suffixes().size()) != c->size()) {
      throw common::InputError(where, "number of multiplier names differs from the number of equations");
    }
    rows += c->size();
    if (rows > nq()) {
      throw common::InputError(where, "more constraint equations than coordinates (" +
                                  std::to_string(rows) + " equations up to this joint, " +
                                  std::to_string(nq()) + " coordinates)");
    }
  }

  names.clear();
  for (const auto& f : forces) {
    const std::string where = ForceWhere(f->name());
    if (f->name().empty()) throw common::InputError("force #" + std::to_string(&f - &forces[0]),
                                            "name is empty");
    if (!names.insert(f->name()).second) throw common::InputError(where, "duplicate force element name");
    check_bodies(where, f->bodies());
  }

  names.clear();
  for (size_t j = 0; j < inputs.size(); ++j) {
    const Input& in = inputs[j];
    if (in.name.empty()) throw common::InputError("input #" + std::to_string(j), "name is empty");
    const std::string where = InputWhere(in.name);
    if (!names.insert(in.name).second) throw common::InputError(where, "duplicate input name");
    if (in.body < 0 || in.body >= nb) {
      throw common::InputError(where, "unknown body index " + std::to_string(in.body) +
                                  " (an input must act on a body)");
    }
    if (in.reaction_body != kGround && (in.reaction_body < 0 || in.reaction_body >= nb)) {
      throw common::InputError(where, "unknown reaction body index " + std::to_string(in.reaction_body));
    }
    if (in.reaction_body == in.body) {
      throw common::InputError(where, "reaction body is the body the input acts on");
    }
  }
}

// Elements are user-extensible: make sure their outputs have the advertised sizes before any
// scattering relies on it.
void DescriptorModel::Impl::CheckElementOutputs() const {
  const Eigen::VectorXd q0 = [&] {
    Eigen::VectorXd q(nq());
    for (size_t b = 0; b < bodies.size(); ++b) q.segment<3>(3 * b) = bodies[b].q0;
    return q;
  }();
  for (size_t k = 0; k < constraints.size(); ++k) {
    const auto& bl = constraint_bodies[k];
    const int n = 3 * static_cast<int>(bl.size()), m = constraints[k]->size();
    Eigen::VectorXd ql(n);
    Gather(bl, q0, &ql);
    ConstraintData d;
    constraints[k]->Calc(ql, &d);
    bool ok = d.phi.size() == m && d.jac.rows() == m && d.jac.cols() == n &&
              static_cast<int>(d.hess.size()) == m;
    for (const auto& h : d.hess) ok = ok && h.rows() == n && h.cols() == n;
    if (!ok) {
      throw common::InputError(JointWhere(constraints[k]->name()),
                       "Calc returned blocks of the wrong size for " + std::to_string(m) +
                           " equations on " + std::to_string(n) + " local coordinates");
    }
  }
  for (size_t e = 0; e < forces.size(); ++e) {
    const auto& bl = force_bodies[e];
    const int n = 3 * static_cast<int>(bl.size());
    Eigen::VectorXd ql(n);
    Gather(bl, q0, &ql);
    ForceData d;
    forces[e]->Calc(ql, Eigen::VectorXd::Zero(n), &d);
    if (d.force.size() != n || d.d_dq.rows() != n || d.d_dq.cols() != n || d.d_dv.rows() != n ||
        d.d_dv.cols() != n) {
      throw common::InputError(ForceWhere(forces[e]->name()),
                       "Calc returned blocks of the wrong size for " + std::to_string(n) +
                           " local coordinates");
    }
  }
}

// Full row rank of Phi_q(q0). When the whole set is deficient, the joints are added one by one
// to find the first whose rows depend on the earlier ones (that joint is the culprit a user
// would remove).
void DescriptorModel::Impl::CheckRank() const {
  if (nlambda == 0) return;
  Eigen::VectorXd q0(nq());
  for (size_t b = 0; b < bodies.size(); ++b) q0.segment<3>(3 * b) = bodies[b].q0;
  Eigen::MatrixXd jt = Eigen::MatrixXd::Zero(nq(), nlambda);  // Phi_q^T
  for (size_t k = 0; k < constraints.size(); ++k) {
    const auto& bl = constraint_bodies[k];
    Eigen::VectorXd ql(3 * bl.size());
    Gather(bl, q0, &ql);
    ConstraintData d;
    constraints[k]->Calc(ql, &d);
    for (size_t b = 0; b < bl.size(); ++b) {
      jt.block(3 * bl[b], offsets[k], 3, d.jac.rows()) =
          d.jac.middleCols(3 * b, 3).transpose();
    }
  }
  auto rank = [](const Eigen::MatrixXd& a) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    qr.setThreshold(kRankThreshold);
    return static_cast<int>(qr.rank());
  };
  if (rank(jt) == nlambda) return;
  for (size_t k = 0; k < constraints.size(); ++k) {
    const int m = constraints[k]->size();
    const int rows = offsets[k] + m;
    const int r = rank(jt.leftCols(rows));
    if (r == rows) continue;
    const std::string where = JointWhere(constraints[k]->name());
    const int own = rank(jt.middleCols(offsets[k], m));
    if (own < m) {
      throw common::InputError(where, "its own constraint rows are linearly dependent at the initial "
                              "configuration (rank " + std::to_string(own) + " of " +
                                  std::to_string(m) + ")");
    }
    throw common::InputError(where, "constraint rows are redundant with earlier joints (rank " +
                                std::to_string(r) + " of " + std::to_string(rows) +
                                " up to this joint, at the initial configuration): remove the "
                                "joint or replace it by one with fewer equations");
  }
}

void DescriptorModel::Impl::BuildPatterns() {
  using Triplet = Eigen::Triplet<double, int>;
  const int n = nq();
  std::vector<Triplet> jac, hess, force;
  for (size_t k = 0; k < constraints.size(); ++k) {
    const auto& bl = constraint_bodies[k];
    for (size_t a = 0; a < bl.size(); ++a) {
      for (int i = 0; i < 3; ++i) {
        for (int r = 0; r < constraints[k]->size(); ++r) {
          jac.emplace_back(offsets[k] + r, 3 * bl[a] + i, 1.0);
        }
        for (size_t b = 0; b < bl.size(); ++b) {
          for (int j = 0; j < 3; ++j) hess.emplace_back(3 * bl[b] + j, 3 * bl[a] + i, 1.0);
        }
      }
    }
  }
  for (const auto& bl : force_bodies) {
    for (int a : bl) {
      for (int b : bl) {
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) force.emplace_back(3 * b + j, 3 * a + i, 1.0);
        }
      }
    }
  }
  phi_q_pattern = PatternFromTriplets(nlambda, n, jac);
  phiT_lambda_q_pattern = PatternFromTriplets(n, n, hess);
  f_q_pattern = PatternFromTriplets(n, n, force);

  // Local -> global value slots, column-major over the local block.
  jac_slots.assign(constraints.size(), {});
  hess_slots.assign(constraints.size(), {});
  for (size_t k = 0; k < constraints.size(); ++k) {
    const auto& bl = constraint_bodies[k];
    const int nl = 3 * static_cast<int>(bl.size()), m = constraints[k]->size();
    for (int c = 0; c < nl; ++c) {
      const int gc = 3 * bl[c / 3] + c % 3;
      for (int r = 0; r < m; ++r) jac_slots[k].push_back(Slot(phi_q_pattern, offsets[k] + r, gc));
      for (int r = 0; r < nl; ++r) {
        hess_slots[k].push_back(Slot(phiT_lambda_q_pattern, 3 * bl[r / 3] + r % 3, gc));
      }
    }
  }
  force_slots.assign(forces.size(), {});
  for (size_t e = 0; e < forces.size(); ++e) {
    const auto& bl = force_bodies[e];
    const int nl = 3 * static_cast<int>(bl.size());
    for (int c = 0; c < nl; ++c) {
      for (int r = 0; r < nl; ++r) {
        force_slots[e].push_back(
            Slot(f_q_pattern, 3 * bl[r / 3] + r % 3, 3 * bl[c / 3] + c % 3));
      }
    }
  }
}

void DescriptorModel::Finalize() {
  Impl& m = *impl_;
  m.RequireBuilding("Finalize");
  m.Validate();

  m.constraint_bodies.clear();
  m.offsets.clear();
  m.nlambda = 0;
  for (const auto& c : m.constraints) {
    m.constraint_bodies.push_back(c->bodies());
    m.offsets.push_back(m.nlambda);
    m.nlambda += c->size();
  }
  m.force_bodies.clear();
  for (const auto& f : m.forces) m.force_bodies.push_back(f->bodies());

  m.CheckElementOutputs();
  m.CheckRank();

  const int n = m.nq();
  m.mass_diagonal.resize(n);
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    m.mass_diagonal.segment<3>(3 * b) << m.bodies[b].mass, m.bodies[b].mass, m.bodies[b].inertia;
  }

  std::vector<Eigen::Triplet<double, int>> bt;
  for (size_t j = 0; j < m.inputs.size(); ++j) {
    const Input& in = m.inputs[j];
    const int comp = in.kind == InputKind::kForceX ? 0 : in.kind == InputKind::kForceY ? 1 : 2;
    bt.emplace_back(3 * in.body + comp, static_cast<int>(j), 1.0);
    if (in.reaction_body != kGround) {
      bt.emplace_back(3 * in.reaction_body + comp, static_cast<int>(j), -1.0);
    }
  }
  m.input_matrix.resize(n, static_cast<int>(m.inputs.size()));
  m.input_matrix.setFromTriplets(bt.begin(), bt.end());
  m.input_matrix.makeCompressed();

  m.BuildPatterns();
  m.finalized = true;
}

// ---------------------------------------------------------------------------------------------
// Dimensions and names

int DescriptorModel::nq() const { return impl_->nq(); }
int DescriptorModel::nlambda() const {
  if (impl_->finalized) return impl_->nlambda;
  int n = 0;
  for (const auto& c : impl_->constraints) n += c->size();
  return n;
}
int DescriptorModel::nu() const { return static_cast<int>(impl_->inputs.size()); }
int DescriptorModel::num_bodies() const { return static_cast<int>(impl_->bodies.size()); }

const Body& DescriptorModel::body(int i) const {
  if (i < 0 || i >= num_bodies()) {
    throw common::InputError("DescriptorModel", "body index " + std::to_string(i) + " out of range");
  }
  return impl_->bodies[i];
}

int DescriptorModel::FindBody(const std::string& name) const {
  for (int i = 0; i < num_bodies(); ++i) {
    if (impl_->bodies[i].name == name) return i;
  }
  return -1;
}

const Constraint& DescriptorModel::constraint(int k) const {
  if (k < 0 || k >= num_constraints()) {
    throw common::InputError("DescriptorModel", "constraint index " + std::to_string(k) + " out of range");
  }
  return *impl_->constraints[k];
}

int DescriptorModel::num_force_elements() const {
  return static_cast<int>(impl_->forces.size());
}

const ForceElement& DescriptorModel::force_element(int k) const {
  if (k < 0 || k >= num_force_elements()) {
    throw common::InputError("DescriptorModel",
                             "force element index " + std::to_string(k) + " out of range");
  }
  return *impl_->forces[k];
}

int DescriptorModel::num_constraints() const {
  return static_cast<int>(impl_->constraints.size());
}

const Eigen::Vector2d& DescriptorModel::gravity() const { return impl_->gravity; }

int DescriptorModel::constraint_offset(int k) const {
  if (k < 0 || k >= num_constraints()) {
    throw common::InputError("DescriptorModel", "constraint index " + std::to_string(k) + " out of range");
  }
  if (impl_->finalized) return impl_->offsets[k];
  int offset = 0;
  for (int i = 0; i < k; ++i) offset += impl_->constraints[i]->size();
  return offset;
}

const Input& DescriptorModel::input(int j) const {
  if (j < 0 || j >= nu()) {
    throw common::InputError("DescriptorModel", "input index " + std::to_string(j) + " out of range");
  }
  return impl_->inputs[j];
}

std::vector<std::string> DescriptorModel::coordinate_names() const {
  std::vector<std::string> names;
  for (const Body& b : impl_->bodies) {
    for (const char* s : {".x", ".y", ".theta"}) names.push_back(b.name + s);
  }
  return names;
}

std::vector<std::string> DescriptorModel::velocity_names() const {
  std::vector<std::string> names;
  for (const Body& b : impl_->bodies) {
    for (const char* s : {".vx", ".vy", ".omega"}) names.push_back(b.name + s);
  }
  return names;
}

std::vector<std::string> DescriptorModel::multiplier_names() const {
  std::vector<std::string> names;
  for (const auto& c : impl_->constraints) {
    for (const std::string& s : c->multiplier_suffixes()) names.push_back(c->name() + "." + s);
  }
  return names;
}

std::vector<std::string> DescriptorModel::input_names() const {
  std::vector<std::string> names;
  for (const Input& in : impl_->inputs) names.push_back(in.name);
  return names;
}

// ---------------------------------------------------------------------------------------------
// Constant parts

const Eigen::VectorXd& DescriptorModel::mass_diagonal() const {
  impl_->RequireFinalized("mass_diagonal()");
  return impl_->mass_diagonal;
}

const SparseMatrix& DescriptorModel::input_matrix() const {
  impl_->RequireFinalized("input_matrix()");
  return impl_->input_matrix;
}

Eigen::VectorXd DescriptorModel::InitialPositions() const {
  Eigen::VectorXd q(nq());
  for (int b = 0; b < num_bodies(); ++b) q.segment<3>(3 * b) = impl_->bodies[b].q0;
  return q;
}

Eigen::VectorXd DescriptorModel::InitialVelocities() const {
  Eigen::VectorXd v(nq());
  for (int b = 0; b < num_bodies(); ++b) v.segment<3>(3 * b) = impl_->bodies[b].v0;
  return v;
}

// ---------------------------------------------------------------------------------------------
// Evaluation

ModelData DescriptorModel::CreateData() const {
  const Impl& m = *impl_;
  m.RequireFinalized("CreateData()");
  ModelData d;
  const int n = m.nq();
  d.phi = Eigen::VectorXd::Zero(m.nlambda);
  d.f = Eigen::VectorXd::Zero(n);
  d.phi_q = m.phi_q_pattern;
  d.phiT_lambda_q = m.phiT_lambda_q_pattern;
  d.phi_q_v_q = m.phi_q_pattern;
  d.f_q = m.f_q_pattern;
  d.f_v = m.f_q_pattern;
  d.constraint_data.resize(m.constraints.size());
  d.force_data.resize(m.forces.size());
  for (const auto& bl : m.constraint_bodies) {
    d.constraint_q.emplace_back(Eigen::VectorXd::Zero(3 * bl.size()));
    d.constraint_v.emplace_back(Eigen::VectorXd::Zero(3 * bl.size()));
  }
  for (const auto& bl : m.force_bodies) {
    d.force_q.emplace_back(Eigen::VectorXd::Zero(3 * bl.size()));
    d.force_v.emplace_back(Eigen::VectorXd::Zero(3 * bl.size()));
  }
  return d;
}

void DescriptorModel::Impl::CheckData(const ModelData& d) const {
  if (d.constraint_data.size() != constraints.size() || d.force_data.size() != forces.size() ||
      d.constraint_q.size() != constraints.size() || d.force_q.size() != forces.size() ||
      d.phi_q.nonZeros() != phi_q_pattern.nonZeros() ||
      d.phiT_lambda_q.nonZeros() != phiT_lambda_q_pattern.nonZeros() ||
      d.f_q.nonZeros() != f_q_pattern.nonZeros() || d.f_v.nonZeros() != f_q_pattern.nonZeros() ||
      d.phi_q_v_q.nonZeros() != phi_q_pattern.nonZeros()) {
    throw common::InputError("DescriptorModel", "ModelData does not belong to this model: create it with "
                                        "CreateData() and keep the sparsity patterns");
  }
}

void DescriptorModel::Impl::EvalConstraints(const Eigen::VectorXd& q, const Eigen::VectorXd* v,
                                            ModelData* d) const {
  for (size_t k = 0; k < constraints.size(); ++k) {
    Gather(constraint_bodies[k], q, &d->constraint_q[k]);
    if (v) Gather(constraint_bodies[k], *v, &d->constraint_v[k]);
    constraints[k]->Calc(d->constraint_q[k], &d->constraint_data[k]);
    d->phi.segment(offsets[k], constraints[k]->size()) = d->constraint_data[k].phi;
  }
}

// out += sum_i w_i hess_i over every element (constraint data must be current).
void DescriptorModel::Impl::AddHessians(const Eigen::VectorXd& w, ModelData* d,
                                        SparseMatrix* out) const {
  double* values = out->valuePtr();
  for (size_t k = 0; k < constraints.size(); ++k) {
    const ConstraintData& cd = d->constraint_data[k];
    const int nl = static_cast<int>(cd.jac.cols());
    const int* slot = hess_slots[k].data();
    for (int r = 0; r < constraints[k]->size(); ++r) {
      const double wr = w[offsets[k] + r];
      if (wr == 0.0) continue;
      const double* h = cd.hess[r].data();
      for (int e = 0; e < nl * nl; ++e) values[slot[e]] += wr * h[e];
    }
  }
}

template <typename Vector>
void DescriptorModel::Impl::EvalForces(const Vector& q, const Vector& v, const Eigen::VectorXd& u,
                                       ModelData* data) const {
  Eigen::VectorXd& f = data->f;
  f.setZero(nq());
  for (size_t b = 0; b < bodies.size(); ++b) f.segment<2>(3 * b) = bodies[b].mass * gravity;
  // f += B u, column by column (no temporary).
  for (int j = 0; j < input_matrix.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(input_matrix, j); it; ++it)
      f[it.row()] += it.value() * u[j];
  for (size_t e = 0; e < forces.size(); ++e) {
    const auto& bl = force_bodies[e];
    Gather(bl, q, &data->force_q[e]);
    Gather(bl, v, &data->force_v[e]);
    forces[e]->Calc(data->force_q[e], data->force_v[e], &data->force_data[e]);
    for (size_t b = 0; b < bl.size(); ++b) {
      f.segment<3>(3 * bl[b]) += data->force_data[e].force.segment<3>(3 * b);
    }
  }
}

void DescriptorModel::Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                           const Eigen::VectorXd& u, ModelData* data) const {
  const Impl& m = *impl_;
  m.RequireFinalized("Calc()");
  CheckSize("q", q, m.nq());
  CheckSize("v", v, m.nq());
  CheckSize("u", u, nu());
  m.CheckData(*data);
  m.EvalConstraints(q, nullptr, data);
  m.EvalForces(q, v, u, data);
}

void DescriptorModel::CalcResidualTerms(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        const Eigen::VectorXd& u, ModelData* data) const {
  const Impl& m = *impl_;
  m.RequireFinalized("CalcResidualTerms()");
  CheckSize("q", q, m.nq());
  CheckSize("v", v, m.nq());
  CheckSize("u", u, nu());
  m.CheckData(*data);
  double* jac_values = data->phi_q.valuePtr();
  for (size_t k = 0; k < m.constraints.size(); ++k) {
    Gather(m.constraint_bodies[k], q, &data->constraint_q[k]);
    ConstraintData& cd = data->constraint_data[k];
    m.constraints[k]->CalcFirstOrder(data->constraint_q[k], &cd);
    const int rows = m.constraints[k]->size();
    data->phi.segment(m.offsets[k], rows) = cd.phi;
    const int* slot = m.jac_slots[k].data();
    const double* jac = cd.jac.data();  // column-major, the slot order
    for (int e = 0; e < rows * static_cast<int>(cd.jac.cols()); ++e) jac_values[slot[e]] = jac[e];
  }
  m.EvalForces(q, v, u, data);
}

void DescriptorModel::CalcDerivatives(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                      const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                                      const Eigen::VectorXd& mu, SparseMatrix* phiT_mu_q,
                                      ModelData* data) const {
  const Impl& m = *impl_;
  CheckSize("mu", mu, m.nlambda);
  CalcDerivatives(q, v, lambda, u, data);
  if (phiT_mu_q->rows() != m.nq() || phiT_mu_q->cols() != m.nq() ||
      phiT_mu_q->nonZeros() != m.phiT_lambda_q_pattern.nonZeros() || !phiT_mu_q->isCompressed()) {
    *phiT_mu_q = m.phiT_lambda_q_pattern;
  }
  std::fill(phiT_mu_q->valuePtr(), phiT_mu_q->valuePtr() + phiT_mu_q->nonZeros(), 0.0);
  m.AddHessians(mu, data, phiT_mu_q);
}

void DescriptorModel::CalcDerivatives(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                      const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                                      ModelData* data) const {
  const Impl& m = *impl_;
  CheckSize("lambda", lambda, m.nlambda);
  Calc(q, v, u, data);  // values, and the element data the blocks are scattered from
  for (size_t k = 0; k < m.constraints.size(); ++k) {
    Gather(m.constraint_bodies[k], v, &data->constraint_v[k]);
  }

  auto zero = [](SparseMatrix* a) { std::fill(a->valuePtr(), a->valuePtr() + a->nonZeros(), 0.0); };
  zero(&data->phi_q);
  zero(&data->phi_q_v_q);
  zero(&data->phiT_lambda_q);
  zero(&data->f_q);
  zero(&data->f_v);

  double* jac_values = data->phi_q.valuePtr();
  double* jv_values = data->phi_q_v_q.valuePtr();
  for (size_t k = 0; k < m.constraints.size(); ++k) {
    const ConstraintData& cd = data->constraint_data[k];
    const Eigen::VectorXd& vl = data->constraint_v[k];
    const int rows = static_cast<int>(cd.jac.rows()), nl = static_cast<int>(cd.jac.cols());
    const int* slot = m.jac_slots[k].data();
    // Column-major traversal matches the slot order.
    for (int c = 0; c < nl; ++c) {
      for (int r = 0; r < rows; ++r) {
        const int s = slot[c * rows + r];
        jac_values[s] = cd.jac(r, c);  // each (joint row, coordinate) belongs to one element
        jv_values[s] = cd.hess[r].col(c).dot(vl);  // (v^T H_r)_c, H_r symmetric
      }
    }
  }
  m.AddHessians(lambda, data, &data->phiT_lambda_q);

  double* fq_values = data->f_q.valuePtr();
  double* fv_values = data->f_v.valuePtr();
  for (size_t e = 0; e < m.forces.size(); ++e) {
    const ForceData& fd = data->force_data[e];
    const int nl = static_cast<int>(fd.d_dq.rows());
    const int* slot = m.force_slots[e].data();
    const double* dq = fd.d_dq.data();
    const double* dv = fd.d_dv.data();
    for (int i = 0; i < nl * nl; ++i) {
      fq_values[slot[i]] += dq[i];
      fv_values[slot[i]] += dv[i];
    }
  }
}

void DescriptorModel::PhiTransposeTimesQ(const Eigen::VectorXd& q, const Eigen::VectorXd& w,
                                         ModelData* data, SparseMatrix* out) const {
  const Impl& m = *impl_;
  m.RequireFinalized("PhiTransposeTimesQ()");
  CheckSize("q", q, m.nq());
  CheckSize("w", w, m.nlambda);
  m.CheckData(*data);
  if (out->rows() != m.nq() || out->cols() != m.nq() ||
      out->nonZeros() != m.phiT_lambda_q_pattern.nonZeros() || !out->isCompressed()) {
    *out = m.phiT_lambda_q_pattern;
  }
  m.EvalConstraints(q, nullptr, data);
  std::fill(out->valuePtr(), out->valuePtr() + out->nonZeros(), 0.0);
  m.AddHessians(w, data, out);
}

double DescriptorModel::KineticEnergy(const Eigen::VectorXd& v) const {
  CheckSize("v", v, nq());
  double t = 0.0;
  for (int b = 0; b < num_bodies(); ++b) {
    const Body& body = impl_->bodies[b];
    t += body.mass * v.segment<2>(3 * b).squaredNorm() + body.inertia * v[3 * b + 2] * v[3 * b + 2];
  }
  return 0.5 * t;
}

double DescriptorModel::PotentialEnergy(const Eigen::VectorXd& q) const {
  const Impl& m = *impl_;
  CheckSize("q", q, nq());
  double energy = 0.0;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    energy -= m.bodies[b].mass * m.gravity.dot(q.segment<2>(3 * b));
  }
  for (const auto& f : m.forces) {
    const std::vector<int> bl = f->bodies();
    Eigen::VectorXd ql(3 * bl.size());
    Gather(bl, q, &ql);
    energy += f->PotentialEnergy(ql);
  }
  return energy;
}

}  // namespace dae
