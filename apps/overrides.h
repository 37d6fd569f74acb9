// `--set PATH=VALUE`: overrides applied to the raw YAML tree of a problem file before it is
// parsed, so that `--set parameters.m=5` propagates through every expression that uses m and
// `--set bodies.rod.mass=5` replaces one entry. PATH is dotted (sequence items by index:
// cost.running.1.weight, gravity.1); keys that themselves contain dots (coordinate names such
// as rod.theta in a target map) are matched greedily. Every component but the last must exist;
// the last may name a new key in an existing map (an optional setting the file left at its
// default), which the strict parser then accepts or rejects, except in `parameters`: a new
// parameter would be one that nothing uses, so a misspelt parameter is an error there. VALUE is read as YAML, so lists
// work too: --set control.bounds.u=[-50,50].
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace apps {

// Throws common::InputError("<file>: --set <assignment>", what) on a malformed assignment or an
// unknown path (with a "did you mean" for near misses).
void ApplyOverride(YAML::Node root, const std::string& assignment, const std::string& file);

}  // namespace apps
