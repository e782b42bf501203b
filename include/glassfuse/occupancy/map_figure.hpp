#pragma once
// The paper's mapping figures: occupied cells of two maps side by side (baseline | fused), seen
// from above (x right, z up the page: the floor plan) or from the side (z right, height up), glass
// cells in blue, opaque cells in grey (darker where more cells stack along the view).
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

// One image, the panels side by side on the same scale; `pixels_per_cell` >= 1. CV_8UC3.
cv::Mat render_figure(const std::vector<FigurePanel>& panels, FigureView view, double resolution_m,
                      int pixels_per_cell = 4);

}  // namespace glassfuse::occupancy
