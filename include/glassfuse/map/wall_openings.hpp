#pragma once
// Openings in the wall of a known pane. Glass comes in walls: a window of several panes, a glass
// facade. A confirmed pane says where its wall's plane is, and in a frame the ToF shows that wall's
// other openings as clearly as it shows the wall: where the rays meet the plane the wall returns at
// the plane's depth, an opening returns nothing or what lies beyond it. An opening that the wall
// encloses below and above (a sill and a lintel: a window, not a doorway whose floor runs in front
// of the plane; or a sill, a lintel above the view, and a pane of the wall sharing that sill) is
// glass the camera has no speckle of yet, at any angle the wall itself is seen at.
// The sonar tells what the ToF cannot: with its whole beam inside an opening it hears glass at the
// plane, or the hole's far side beyond it. docs/map.md, "Openings in a known wall". No DDS, no I/O.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/depth_image.hpp"

namespace glassfuse {

struct WallOpeningParams {
  double depth_margin_m = 0.1;        // a return within this of the plane is the wall
  double max_depth_m = 4.0;           // the plane is looked at up to this depth
  double rim_fraction = 0.75;         // share of the rim that must be the wall, and of the columns it closes
  double max_incidence_deg = 70.0;    // beyond this the wall itself returns too little to tell
  int min_area_px = 400;              // smaller see-through blobs are dropouts, not openings
  double sonar_half_angle_deg = 10.0; // the sonar's beam about the optical axis; 0 = no sonar evidence
};

// A confirmed pane of the wall, as heights along the camera's up (-y) in the camera frame, m: where
// its outline's lowest and highest points lie.
struct PaneBand {
  double bottom_m = 0, top_m = 0;
};

// The frame's sonar reading, when fresh and in range (the pipeline's SonarStatus::kUsed).
struct SonarEcho {
  bool heard = false;
  double range_m = 0;
};

// One opening: grid cells (WallOpeningFinder::kCellPx square) whose ray meets the plane with no
// return at or before it, 4-connected, enclosed by the wall.
struct WallOpening {
  struct Run {
    int row, first, last;  // cells first..last (inclusive) of grid row `row`
  };
  std::vector<Run> runs;   // the outer span of each of its grid rows, top to bottom
  int area_cells = 0;
  int rim_wall = 0, rim_other = 0;  // 4-neighbour cells: the wall at the plane / anything else
};

class WallOpeningFinder {
 public:
  static constexpr int kCellPx = 4;  // one depth sample per 4x4 pixels: 1/16 of the frame's cost
  // An echo says the sonar heard beyond a plane only past this share of its distance (and the
  // depth margin): the MB1020 does not compensate the speed of sound (about 0.17 % per kelvin).
  // The caller has moved the reading to the frame's stamp (MapStage::sonar_range_at_frame).
  static constexpr double kSonarRangeFraction = 0.05;
  // Whether an echo at `range_m` comes from beyond a plane `distance_m` away along the axis: the
  // one test of the openings' veto and of the map's sonar check.
  static bool echo_beyond(double range_m, double distance_m, double margin_m) {
    return range_m > distance_m * (1 + kSonarRangeFraction) + margin_m;
  }

  // `samples`: the frame's returns, one per cell (at its centre pixel), before the sonar filter. The plane is
  // normal . X = offset in the camera frame (normal unit, pointing away from the camera: offset
  // > 0). A negative sample is glass already in the frame's mask, at minus that depth. Returns
  // how many openings the wall encloses: opening(0) .. opening(n - 1), valid until the next call.
  // `sonar`: the frame's echo (the sonar shares the optical axis): an opening that holds its whole
  // beam and that it hears beyond the plane is a hole, not glass. `panes`: the wall's confirmed
  // panes, which say how high its windows reach where the image's top edge cuts an opening.
  size_t find(const cv::Mat& samples, const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k,
              const WallOpeningParams& params, const SonarEcho& sonar = {}, const std::vector<PaneBand>& panes = {});
  const WallOpening& opening(size_t i) const { return openings_[i]; }
  // Of the last call's enclosed openings, those the sonar heard through (not returned).
  int heard_through() const { return heard_through_; }

 private:
  // Fills cells_; false when nothing in view lies in the plane (no opening can be closed).
  bool classify(const cv::Mat& samples, const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k,
                const WallOpeningParams& params);
  // Whether the sonar's beam lies on the plane, facing it; then beam_cells_ and beam_distance_m_ hold.
  bool aim_beam(const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k, const WallOpeningParams& params);
  bool beam_inside(int candidate);  // every beam cell is in `candidate`
  // Groups the see-through cells into candidates_ (4-connected), with their runs in run_order_.
  void label_candidates();
  int find_root(int run);
  void unite(int a, int b);
  // Whether the wall from cell row `from` down column `x` ends in anything but another opening.
  bool sill_below(int x, int from) const;
  // Whether a pane of `panes` has its sill at column x's (cell row `sill`) and reaches above the view.
  bool pane_like(int x, int sill, const std::vector<PaneBand>& panes) const;

  struct BeamKey {
    double fx = 0, fy = 0, cx = 0, cy = 0, half_angle = 0;
    int rows = 0, cols = 0;
    bool operator==(const BeamKey& o) const {
      return fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy && half_angle == o.half_angle && rows == o.rows &&
             cols == o.cols;
    }
  };

  // The first and last cell of candidate `label` along one grid column or row.
  struct Span {
    int label = 0, first = 0, last = -1;
    void add(int l, int at) {
      if (label != l) {
        label = l;
        first = last = at;
      } else {
        first = std::min(first, at);
        last = std::max(last, at);
      }
    }
  };

  cv::Mat cells_;                // per cell: what its sample shows of the plane (wall_openings.cpp)
  // A run of see-through cells in one grid row, and the union-find over runs.
  struct CellRun {
    int row, first, last;  // cells first..last (inclusive)
    int parent;            // union-find: the root is the candidate's first run in raster order
    int candidate = 0;
  };
  // A connected set of see-through cells: an opening if the wall encloses and closes it.
  struct Candidate {
    int top, bottom, left, right;  // cell bounds
    int area;                      // cells
    int rim_wall, rim_other;       // 4-neighbour pairs with the wall at the plane / anything else
  };

  std::vector<CellRun> runs_;    // raster order
  std::vector<Candidate> candidates_;  // in the order of their first cell in raster order
  std::vector<int> run_order_;   // run indices grouped by candidate: group c is [group_begin_[c], group_begin_[c + 1])
  std::vector<int> group_begin_, group_fill_;
  cv::Mat beam_marks_;           // beam_inside's: its last call's stamp on that candidate's cells (CV_32SC1)
  int beam_stamp_ = 0;
  std::vector<Span> column_spans_;  // find's: the candidate's extent per column
  std::vector<float> ray_x_;     // per cell column: (u - cx) / fx
  std::vector<int32_t> code_;    // classify's scratch: one row's cells before they are packed
  BeamKey beam_key_;
  std::vector<cv::Point> beam_cells_;  // the cells inside the sonar's beam (empty: the beam leaves the image)
  double beam_distance_m_ = 0;   // the plane's distance along the optical axis
  Eigen::Vector3d normal_ = Eigen::Vector3d::UnitZ();  // the plane of the current find()
  double offset_ = 0;
  CameraIntrinsics k_;
  std::vector<WallOpening> openings_;  // the first found_ are this frame's; the rest keep their buffers
  size_t found_ = 0;
  int heard_through_ = 0;
};

}  // namespace glassfuse
