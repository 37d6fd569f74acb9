// dmoc: the command line (README, "The command line"). Parses the arguments with CLI11 and hands
// over to apps/commands.h; every invalid input, on the command line too, ends here as one line
// on stderr, exit code 2.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/batch_mpi.h"
#include "apps/commands.h"
#include "apps/option_tables.h"
#include "apps/suggest.h"
#include "common/input_error.h"

#ifndef DMOC_VERSION
#error "DMOC_VERSION (the CMake project version) must be defined"
#endif

namespace {

// An integer option that must be at least `least`: CLI11's own range check prints the range of
// a double, 300 digits long.
CLI::Validator AtLeast(int least) {
  return CLI::Validator(
      [least](std::string& text) -> std::string {
        int value = 0;
        if (!CLI::detail::lexical_cast(text, value)) return "expected an integer, got '" + text + "'";
        if (value < least) return "must be at least " + std::to_string(least) + ", got " + text;
        return "";
      },
      "INT>=" + std::to_string(least));
}

// dmoc batch, in an MPI session when an MPI launcher started it (apps/batch_mpi.h). Every rank
// meets the same input errors: rank 0 alone reports them, so a K-rank run prints each once.
int RunBatchCommand(const apps::BatchOptions& batch, const std::vector<std::string>& merge) {
  try {
    apps::MpiSession mpi;
    if (!merge.empty()) {
      if (!batch.manifest.empty()) {
        throw common::InputError("--merge", "takes output directories, not a MANIFEST ('" +
                                                batch.manifest + "')");
      }
      if (!batch.shard.empty()) throw common::InputError("--shard", "does not apply to --merge");
    } else if (batch.manifest.empty()) {
      throw common::InputError("batch", "a MANIFEST or --merge DIR... is required");
    }
    if (!merge.empty()) return apps::MpiRank() == 0 ? apps::RunBatchMerge(merge, batch.out) : 0;
    return apps::RunBatch(batch);
  } catch (const common::InputError& e) {
    if (apps::MpiRank() == 0) std::fprintf(stderr, "error: %s\n", e.what());
    return apps::kExitInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return apps::kExitNumericalFailure;
  }
}

std::vector<std::string> CommandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  return names;
}

// Parses; a parse error becomes one line and exit code 2, help and --version exit 0. Returns -1
// when the command should run.
int Parse(CLI::App& app, int argc, char** argv) {
  const std::vector<std::string> commands = CommandNames(app);
  const std::string commands_list = apps::QuotedList(commands);
  // A first word that is no option and no command: CLI11 would say "a subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const std::string& c : commands) known = known || c == argv[1];
    if (!known) {
      std::fprintf(stderr, "error: unknown command '%s'%s; commands: %s (dmoc --help)\n", argv[1],
                   apps::DidYouMean(argv[1], commands).c_str(), commands_list.c_str());
      return apps::kExitInputError;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    if (app.get_subcommands().empty()) {
      message = (argc > 1 ? "unknown option '" + std::string(argv[1]) + "'; " : std::string()) +
                "a command is required: " + commands_list;
    }
    std::fprintf(stderr, "error: %s (dmoc --help)\n", message.c_str());
    return apps::kExitInputError;
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dmoc: optimal control of planar multibody systems in descriptor coordinates"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "all subcommands' options");
  app.set_version_flag("--version", std::string("dmoc ") + DMOC_VERSION);

  apps::RunOptions run;
  auto add_run_options = [&](CLI::App* sub, bool outputs) {
    sub->add_option("FILE", run.file, "problem file (YAML or JSON)")->required();
    sub->add_option("--set", run.overrides,
                    "override a value of the file by its dotted path: --set bodies.rod.mass=5 "
                    "(repeatable)")
        ->take_all()
        ->allow_extra_args(false);
    if (outputs) {
      sub->add_option("--out", run.out, "output directory (default out/<problem name>)");
      sub->add_flag("--plot", run.plot,
                    "also write figures: controls, coordinates, velocities, reactions");
      sub->add_option("--format", run.plot_format, "with --plot: png (default), pdf or svg");
      sub->add_option("--columns", run.plot_columns,
                      "with --plot: one figure 'columns' of these trajectory columns instead")
          ->delimiter(',');
    }
  };
  CLI::App* check = app.add_subcommand("check", "validate a problem file and its model");
  add_run_options(check, false);
  check->add_flag("--gradient", run.gradient,
                  "also check the adjoint gradient at the initial guess (central differences and "
                  "Taylor test)");
  CLI::App* simulate = app.add_subcommand("simulate", "forward simulation only");
  add_run_options(simulate, true);
  simulate->add_option("--controls", run.controls,
                       "CSV with columns t and one per input (linear in t), or a solve's "
                       "summary.json (its exact control; default: the file's initial guess)");

  CLI::App* solve = app.add_subcommand("solve", "solve the optimal control problem");
  add_run_options(solve, true);
  solve->add_flag("--quiet", run.quiet, "no iteration log");
  solve->add_option("--threads", run.threads,
                    "threads (default: the machine's cores); the Gauss-Newton model's backward "
                    "solves split across two")
      ->check(AtLeast(1));
  solve->add_option("--init", run.init,
                    "start from the control of a solve's summary.json (same control grid) "
                    "instead of the file's initial guess");

  CLI::App* reference =
      app.add_subcommand("reference", "minimal-coordinate reference solution of the problem");
  add_run_options(reference, true);
  reference->add_flag("--quiet", run.quiet, "no continuation log");

  std::string dir_a, dir_b;
  bool compare_plot = false;
  CLI::App* compare = app.add_subcommand("compare", "differences between two output directories");
  compare->add_option("DIR_A", dir_a, "first run's output directory")->required();
  compare->add_option("DIR_B", dir_b, "second run's output directory")->required();
  compare->add_flag("--plot", compare_plot,
                    "overlay A and B with their difference below, figures written into DIR_A");
  std::vector<std::string> compare_columns;
  compare->add_option("--columns", compare_columns,
                      "with --plot: the columns to plot (default: the first dozen)")
      ->delimiter(',');
  std::string compare_format;
  compare->add_option("--format", compare_format, "with --plot: png (default), pdf or svg");

  apps::DesignRunOptions design_run;
  CLI::App* design = app.add_subcommand("design", "solve a mechanism design problem (a design file)");
  design->add_option("FILE", design_run.file, "design file (YAML, top-level key design:)")->required();
  design->add_option("--set", design_run.overrides, "override a value of the file by its dotted path")
      ->take_all()
      ->allow_extra_args(false);
  design->add_option("--out", design_run.out, "output directory (default out/<design name>)");
  design->add_option("--method", design_run.method, "gradient_projection (default) or ipopt");
  design->add_option("--max-iterations", design_run.max_iterations, "iteration limit (default 3000)")
      ->check(CLI::PositiveNumber);
  design->add_flag("--quiet", design_run.quiet, "no report");
  design->add_flag("--plot", design_run.plot,
                   "figures: the mechanism and paths, grid-point constraints, forces");
  design->add_option("--format", design_run.format, "with --plot: png (default), pdf or svg");

  apps::BatchOptions batch;
  CLI::App* batch_cmd = app.add_subcommand("batch", "run many jobs in parallel, resumably");
  batch_cmd->add_option("MANIFEST", batch.manifest, "job list (one per line, or YAML)");
  batch_cmd->add_option("--jobs,-j", batch.jobs, "threads (default 1; of each rank under mpirun)")
      ->check(AtLeast(1));
  batch_cmd->add_option("--out", batch.out, "output directory")->required();
  batch_cmd->add_option("--shard", batch.shard,
                        "i/n: only the jobs k with (k - 1) mod n = i (a job array's task)");
  std::vector<std::string> merge_dirs;
  batch_cmd->add_option("--merge", merge_dirs,
                        "combine these batch output directories (shards) into --out");

  CLI::App* options_cmd = app.add_subcommand(
      "options", "print the reference of the solver: section's keys (apps/PROBLEM_FORMAT.md)");

  if (const int code = Parse(app, argc, argv); code >= 0) return code;
  try {
    if (check->parsed()) return apps::RunCheck(run);
    if (simulate->parsed()) return apps::RunSimulate(run);
    if (solve->parsed()) return apps::RunSolve(run);
    if (reference->parsed()) return apps::RunReference(run);
    if (compare->parsed()) return apps::RunCompare(dir_a, dir_b, compare_plot, compare_columns,
                                                   compare_format);
    if (batch_cmd->parsed()) return RunBatchCommand(batch, merge_dirs);
    if (design->parsed()) return apps::RunDesign(design_run);
    if (options_cmd->parsed()) {
      std::fputs(apps::OptionsReference().c_str(), stdout);
      return apps::kExitOk;
    }
  } catch (const common::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return apps::kExitInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return apps::kExitNumericalFailure;
  }
  return apps::kExitInputError;
}
