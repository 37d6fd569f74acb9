#include "bench/baselines/radau_baseline.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "problems/reference/collocation_reference.h"

namespace baselines {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t mid = v.size() / 2;
  return v.size() % 2 == 1 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
}

// "pd-2b" -> "PD-2b" (the catalogue's ids).
std::string CatalogueId(const std::string& name) {
  std::string id;
  for (char c : name) id += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (id != "sm-1c" && id != "pd-2b" && id != "mp-3b")
    throw std::invalid_argument("unknown problem id '" + name + "' (sm-1c, pd-2b, mp-3b)");
  for (size_t i = 0; i < id.size() && id[i] != '-'; ++i)
    id[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(id[i])));
  return id;
}

}  // namespace

RadauBaselineResult SolveRadauBaseline(const std::string& name, int N, int repetitions) {
  if (N < 1 || repetitions < 1)
    throw std::invalid_argument("N and repetitions must be at least 1");
  const problems::CollocationCase c = problems::CollocationCase::Catalogue(CatalogueId(name));
  problems::CollocationOptions o;
  o.intervals = N;
  o.guess = problems::CollocationGuess::kAuto;
  o.tol = 1e-8;
  o.constr_viol_tol = 1e-8;
  o.mu_strategy = "adaptive";
  o.output_points = 2;
  o.check_points_per_interval = 1;
  problems::CollocationResult r = problems::SolveCollocationReference(c, o);  // warm-up
  RadauBaselineResult out;
  std::vector<double> cpu;
  for (int k = 0; k < repetitions; ++k) {
    r = problems::SolveCollocationReference(c, o);
    out.all_seconds.push_back(r.seconds);
    cpu.push_back(r.cpu_seconds);
  }
  out.intervals = N;
  out.seconds = Median(out.all_seconds);
  out.cpu_seconds = Median(cpu);
  out.iterations = r.iterations;
  out.converged = r.converged;
  out.status = r.status;
  out.J = r.J;
  out.J_simulated = r.converged ? problems::ResimulatedCost(c, r) : 0.0;
  return out;
}

}  // namespace baselines
