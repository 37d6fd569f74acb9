#include "tests/fuzz/fuzz_entries.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "apps/batch_manifest.h"
#include "apps/expression.h"
#include "apps/loaded_problem.h"
#include "common/input_error.h"

namespace fuzz {
namespace {

// One scratch file per process and name: the readers take paths, as on the command line.
std::string ScratchFile(const std::string& name, const std::string& content) {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp && *tmp ? tmp : "/tmp");
  }();
  const std::string path = dir + "/dmoc_fuzz_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
  return path;
}

struct Scratch {
  explicit Scratch(std::string p) : path(std::move(p)) {}
  ~Scratch() { std::remove(path.c_str()); }
  std::string path;
};

// The problem the controls CSV is read against: one input u on [0, 1].
const apps::LoadedProblem& Pendulum() {
  static const apps::LoadedProblem p = [] {
    const Scratch file(ScratchFile("pendulum.yaml", R"(name: pend
parameters: {m: 2, l: 0.5, th: -1}
bodies:
  rod: {mass: m, inertia: m*l^2/3, position: [l*cos(th), l*sin(th)], angle: th}
joints:
  pin: {type: revolute, body: rod, point: [-l, 0], other: ground}
inputs:
  u: {type: torque, body: rod}
initial_state: {hold: [rod.theta]}
horizon: {t0: 0, tf: 1}
control: {intervals: 5, initial_guess: {u: 0}}
cost:
  running:
    - {type: control, inputs: [u], weight: 1}
)"));
    return apps::LoadProblem(file.path, {});
  }();
  return p;
}

}  // namespace

void ProblemFileInput(const std::string& data) {
  std::vector<std::string> overrides;
  std::istringstream lines(data);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));
  }
  const Scratch file(ScratchFile("problem.yaml", data));
  apps::LoadProblem(file.path, overrides);
}

void ExpressionInput(const std::string& data) {
  apps::ExpressionScope scope;
  scope.resolve = [](const std::string& name, double* value) {
    if (name == "m") *value = 2.0;
    else if (name == "l") *value = 0.5;
    else if (name == "theta0") *value = -0.5236;
    else if (name == "t") *value = 0.25;
    else return false;
    return true;
  };
  scope.names = [] { return std::vector<std::string>{"m", "l", "theta0", "t"}; };
  apps::EvaluateExpression(data, scope);
}

void BatchManifestInput(const std::string& data) {
  const Scratch file(ScratchFile("manifest", data));
  apps::ReadManifest(file.path);
}

void ControlsCsvInput(const std::string& data) {
  const apps::LoadedProblem& p = Pendulum();
  const Scratch file(ScratchFile("controls.csv", data));
  const auto u = apps::TabulatedControlFromCsv(p, file.path);
  const std::vector<double> breakpoints = u->Breakpoints();
  Eigen::VectorXd value, rate;
  for (size_t piece = 0; piece <= breakpoints.size(); ++piece) {
    const double begin = piece == 0 ? p.spec.t0 : breakpoints[piece - 1];
    const double end = piece == breakpoints.size() ? p.spec.tf : breakpoints[piece];
    u->Eval(0.5 * (begin + end), static_cast<int>(piece), &value, &rate);
    if (!value.allFinite() || !rate.allFinite()) {
      throw std::logic_error("the control read from the CSV is not finite");
    }
  }
}

void InitializeFuzzing() { ::setenv("DMOC_MEMORY_LIMIT_GB", "0.25", /*overwrite=*/0); }

void RunOne(void (*entry)(const std::string&), const unsigned char* data, size_t size) {
  try {
    entry(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const common::InputError&) {
  } catch (const apps::ExpressionError&) {
  }
}

}  // namespace fuzz
