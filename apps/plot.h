// Line plots as PNG files with cairo: axes with "nice" ticks (1, 2, 5 x 10^k), grid, labels,
// title and a legend; several series overlaid (a descriptor solution against its reference,
// say: the second one dashed). No plotting stack needed, text through cairo's toy font API.
#pragma once

#include <string>
#include <vector>

#include "dae/descriptor_model.h"
#include "dae/trajectory.h"

namespace apps {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  bool dashed = false;
};

struct Figure {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};

// Renders and writes the PNG atomically. Throws common::InputError(path, ...) if writing fails.
void WritePng(const Figure& figure, const std::string& path, int width = 900, int height = 540);

// Tick positions covering [lo, hi] with about `target` steps of 1, 2 or 5 x 10^k.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

// controls.png, coordinates.png, velocities.png and reactions.png of a trajectory in `dir`;
// returns the paths written (reactions.png only when the model has joints).
std::vector<std::string> WriteTrajectoryPlots(const std::string& dir,
                                              const dae::DescriptorModel& model,
                                              const dae::Trajectory& trajectory,
                                              const std::string& title);

}  // namespace apps
