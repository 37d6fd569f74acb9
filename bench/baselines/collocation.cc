#include "bench/baselines/collocation.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <stdexcept>

#include "bench/baselines/arm_model.h"
#include "bench/baselines/hermite_simpson_nlp.h"
#include "bench/baselines/pendulum_model.h"

namespace baselines {
namespace {

const char* StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt_Error";
  }
}

double ProcessCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t mid = v.size() / 2;
  return v.size() % 2 == 1 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
}

template <class Model>
BaselineResult Solve(int N, int repetitions, const CollocationOptions& options) {
  Ipopt::SmartPtr<HermiteSimpsonNlp<Model>> nlp = new HermiteSimpsonNlp<Model>(N);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", options.tol);
  app->Options()->SetStringValue("mu_strategy", options.mu_strategy);
  app->Options()->SetStringValue("linear_solver", options.linear_solver);
  app->Options()->SetStringValue("hessian_approximation", "exact");
  app->Options()->SetIntegerValue("max_iter", options.max_iter);
  app->Options()->SetNumericValue("nlp_scaling_max_gradient", options.nlp_scaling_max_gradient);
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("derivative_test", options.derivative_test);
  if (options.print_level >= 5) app->Options()->SetStringValue("print_timing_statistics", "yes");
  BaselineResult result;
  result.nu = Model::nu;
  result.J_reference = Model::kReferenceJ;
  Ipopt::ApplicationReturnStatus status = app->Initialize(options.options_file);
  if (status != Ipopt::Solve_Succeeded) {
    result.status = StatusName(status);
    return result;
  }
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = Ipopt::GetRawPtr(nlp);
  status = app->OptimizeTNLP(tnlp);  // warm-up: page in code, allocate MUMPS
  std::vector<double> cpu;
  for (int r = 0; r < repetitions; ++r) {
    const double cpu_start = ProcessCpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    status = app->OptimizeTNLP(tnlp);
    const auto stop = std::chrono::steady_clock::now();
    cpu.push_back(ProcessCpuSeconds() - cpu_start);
    result.all_seconds.push_back(std::chrono::duration<double>(stop - start).count());
  }
  result.seconds = Median(result.all_seconds);
  result.cpu_seconds = Median(cpu);
  result.status = StatusName(status);
  result.converged = status == Ipopt::Solve_Succeeded;
  result.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : -1;
  const std::vector<double>& z = nlp->solution();
  if (z.empty()) return result;
  result.J = nlp->Objective(z.data());
  for (int k = 0; k <= N; ++k) result.t.push_back(Model::kTf * k / N);
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < Model::nu; ++j) result.u.push_back(z[nlp->ControlIndex(k) + j]);
  return result;
}

template <class Model>
double Simulate(const std::vector<double>& u, int N) {
  constexpr int nx = Model::nx, nq = Model::nq, nu = Model::nu;
  if (static_cast<int>(u.size()) != N * nu)
    throw std::invalid_argument("SimulatedCost: u has " + std::to_string(u.size()) +
                                " values, expected N * nu = " + std::to_string(N * nu));
  // Augmented state (x, integral of r / 2).
  auto rhs = [](const double* y, const double* uk, double* f) {
    for (int i = 0; i < nq; ++i) f[i] = y[nq + i];
    Model::Acceleration(y, uk, f + nq);
    f[nx] = 0.5 * Model::RunningCost(y, uk, f + nq);
  };
  double y[nx + 1];
  Model::InitialState(y);
  y[nx] = 0.0;
  constexpr int kSteps = 64;
  const double h = Model::kTf / N / kSteps;
  for (int k = 0; k < N; ++k) {
    const double* uk = u.data() + k * nu;
    for (int s = 0; s < kSteps; ++s) {
      double k1[nx + 1], k2[nx + 1], k3[nx + 1], k4[nx + 1], tmp[nx + 1];
      rhs(y, uk, k1);
      for (int i = 0; i <= nx; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
      rhs(tmp, uk, k2);
      for (int i = 0; i <= nx; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
      rhs(tmp, uk, k3);
      for (int i = 0; i <= nx; ++i) tmp[i] = y[i] + h * k3[i];
      rhs(tmp, uk, k4);
      for (int i = 0; i <= nx; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
  }
  return Model::TerminalCost(y) + y[nx];
}

void CheckArguments(int N, int repetitions) {
  if (N < 1) throw std::invalid_argument("SolveCollocation: N = " + std::to_string(N) + " < 1");
  if (repetitions < 1)
    throw std::invalid_argument("SolveCollocation: repetitions = " + std::to_string(repetitions) +
                                " < 1");
}

// Catalogue ids are lower case in file names ("pd-2b"), upper case in docs/catalogue.md ("PD-2b").
std::string Lower(std::string id) {
  for (char& c : id) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return id;
}

[[noreturn]] void UnknownId(const std::string& id) {
  throw std::invalid_argument("collocation baseline: unknown problem id '" + id +
                              "' (known: pd-2b, mp-3b)");
}

}  // namespace

BaselineResult SolveCollocation(const std::string& id, int N, int repetitions) {
  return SolveCollocation(id, N, repetitions, CollocationOptions());
}

BaselineResult SolveCollocation(const std::string& name, int N, int repetitions,
                                const CollocationOptions& options) {
  CheckArguments(N, repetitions);
  const std::string id = Lower(name);
  if (id == "pd-2b") return Solve<PendulumModel>(N, repetitions, options);
  if (id == "mp-3b") return Solve<ArmModel>(N, repetitions, options);
  UnknownId(id);
}

double SimulatedCost(const std::string& name, const std::vector<double>& u, int N) {
  const std::string id = Lower(name);
  if (N < 1) throw std::invalid_argument("SimulatedCost: N = " + std::to_string(N) + " < 1");
  if (id == "pd-2b") return Simulate<PendulumModel>(u, N);
  if (id == "mp-3b") return Simulate<ArmModel>(u, N);
  UnknownId(id);
}

double ReferenceCost(const std::string& name) {
  const std::string id = Lower(name);
  if (id == "pd-2b") return PendulumModel::kReferenceJ;
  if (id == "mp-3b") return ArmModel::kReferenceJ;
  UnknownId(id);
}

}  // namespace baselines
