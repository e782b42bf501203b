#pragma once
// The paper's mapping figures: occupied cells of two maps side by side (baseline | fused), seen
// from above (x right, z up the page: the floor plan) or from the side (z right, height up), glass
// cells in blue, opaque cells in grey (darker where more cells stack along the view); axes with
// ticks in metres, a scale bar, the camera's path and a legend.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "glassfuse/occupancy/occupancy_map.hpp"

namespace glassfuse::occupancy {

enum class FigureView { kTop, kSide };

struct FigurePanel {
  std::string title;
  std::vector<OccupiedCell> cells;
};

// The band at the bottom of the figure that holds the legend.
constexpr int kMapLegendHeight = 26;

// One image, the panels side by side on the same scale; `pixels_per_cell` >= 1. CV_8UC3.
// `trajectory`: the camera's positions in the world (drawn in every panel), may be empty.
cv::Mat render_figure(const std::vector<FigurePanel>& panels, FigureView view, double resolution_m,
                      int pixels_per_cell = 4, const std::vector<Eigen::Vector3d>& trajectory = {});

}  // namespace glassfuse::occupancy
