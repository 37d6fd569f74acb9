// design_timing [RESULTS.md]: times one design iteration of DS-1 and DS-5 — the analyses over the
// grid (one DesignEvaluation) and all sensitivities (every functional's gradient, each grid point
// of a grid-point functional) — for the design file and for the same problem built in code
// (design/catalogue.h), then the minimisers' totals (dmoc design, both methods) beside the
// independent reference's NLP solve (dmoc reference: the four-bar in closed form, central
// differences, IPOPT) in the same run. Medians of repeated runs; wall-clock, so indicative only.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/design_file.h"
#include "design/catalogue.h"
#include "design/design_evaluation.h"

namespace {

double MedianSeconds(int repeats, const std::function<void()>& work) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    work();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Every gradient one iteration of the minimisers may ask for; returns the adjoint solves.
int AllSensitivities(const design::DesignProblem& p, design::DesignEvaluation* e) {
  e->Gradient(p.cost);
  for (const auto& c : p.constraints) {
    if (c.functional.kind() == design::FunctionalKind::kGridPoint) {
      for (size_t j = 0; j < p.grid.alphas.size(); ++j) e->PointGradient(c.functional, j);
    } else {
      e->Gradient(c.functional);
    }
  }
  return e->adjoint_solves();
}

struct IterationTimes {
  double analysis = 0, sensitivities = 0;
  int adjoint_solves = 0;
};

IterationTimes TimeIteration(const design::DesignProblem& p, int repeats) {
  IterationTimes t;
  t.analysis = MedianSeconds(repeats, [&] {
    design::DesignEvaluation e(p.mechanism, p.grid, p.start, p.analysis);
  });
  const double both = MedianSeconds(repeats, [&] {
    design::DesignEvaluation e(p.mechanism, p.grid, p.start, p.analysis);
    t.adjoint_solves = AllSensitivities(p, &e);
  });
  t.sensitivities = both - t.analysis;
  return t;
}

nlohmann::json Summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string source = DMOC_SOURCE_DIR;
  const std::string out = std::filesystem::temp_directory_path() / "design_timing";
  std::string report = "# Design iteration timings (bench/design/design_timing.cc)\n\n";
  report += "Medians of repeated runs on this machine (wall clock, shared cores: indicative).\n\n";
  report += "| problem | source | grid points | one analysis pass [ms] | per grid point [us] | "
            "all sensitivities [ms] | adjoint solves | per adjoint solve [us] |\n";
  report += "|---|---|---|---|---|---|---|---|\n";
  struct Case {
    std::string name, file;
    design::DesignProblem code;
  };
  std::vector<Case> cases = {{"ds-1", "problems/ds-1.yaml", design::Ds1Problem()},
                             {"ds-5", "problems/ds-5.yaml", design::Ds5Problem(72)}};
  for (const Case& c : cases) {
    const design::DesignProblem file = apps::ReadDesignFile(source + "/" + c.file);
    for (const auto& [label, p] : {std::pair<std::string, const design::DesignProblem*>{"file", &file},
                                   {"code", &c.code}}) {
      const IterationTimes t = TimeIteration(*p, c.name == "ds-1" ? 41 : 11);
      const double n = p->grid.alphas.size();
      report += fmt::format("| {} | {} | {} | {:.3f} | {:.1f} | {:.3f} | {} | {:.1f} |\n", c.name,
                            label, n, 1e3 * t.analysis, 1e6 * t.analysis / n,
                            1e3 * t.sensitivities, t.adjoint_solves,
                            1e6 * t.sensitivities / std::max(1, t.adjoint_solves));
      std::fflush(stdout);
    }
  }
  report += "\n| problem | solve | cost | iterations | analyses | adjoint solves | wall [s] |\n";
  report += "|---|---|---|---|---|---|---|\n";
  for (const Case& c : cases) {
    for (const std::string method : {"gradient_projection", "ipopt"}) {
      apps::DesignRunOptions o;
      o.file = source + "/" + c.file;
      o.method = method;
      o.out = out + "/" + c.name + "-" + method;
      o.quiet = true;
      apps::RunDesign(o);
      const nlohmann::json s = Summary(o.out);
      report += fmt::format("| {} | dmoc design --method {} (file) | {:.6g} | {} | {} | {} | {:.2f} |\n",
                            c.name, method, s["cost"].get<double>(), s["iterations"].get<int>(),
                            s["analyses"].get<int>(), s["adjoint_solves"].get<int>(),
                            s["wall_seconds"].get<double>());
    }
    apps::RunOptions r;
    r.file = source + "/" + c.file;
    r.out = out + "/" + c.name + "-reference";
    r.quiet = true;
    apps::RunReference(r);
    const nlohmann::json s = Summary(r.out);
    report += fmt::format("| {} | dmoc reference (four-bar, central differences: 2 x variables analyses more per gradient, IPOPT) | {:.6g} | "
                          "{} | {} | - | {:.2f} |\n",
                          c.name, s["cost"].get<double>(), s["iterations"].get<int>(),
                          s["analyses"].get<int>(), s["wall_seconds"].get<double>());
  }
  std::fputs(report.c_str(), stdout);
  if (argc > 1) std::ofstream(argv[1]) << report;
  return 0;
}
