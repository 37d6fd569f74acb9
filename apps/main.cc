// dmoc: the command line (README "Command line").
#include <cstdio>
#include <iostream>

#include "apps/problem_file.h"
#include "dae/input_error.h"

int main(int argc, char** argv) {
  try {
    std::vector<std::string> sets;
    for (int i = 2; i < argc; ++i) sets.push_back(argv[i]);
    apps::ProblemSpec spec = apps::ReadProblemFile(argv[1], sets);
    std::printf("%s: %zu bodies\n", spec.name.c_str(), spec.bodies.size());
  } catch (const dae::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
