#pragma once
// The map stage: runs on the pipeline's result of a frame with a pose. It places the frame's
// speckle detections in the world (PaneMap::integrate), then draws every confirmed pane in view
// (plane depth per pixel, clipped to its polygon) and fills it where the frame has no return in
// front of it, after the sonar filter: the speckle fill's rule, so an object before the glass stays.
// A pane the sonar hears past, facing it, is not drawn (docs/map.md, stage 4).
// Map-filled pixels get their own detection with source kMap; the mask stays 255 = glass. Then the
// walls of the confirmed panes in view are searched for openings (wall_openings.hpp): each is
// filled the same way and observed into the map.
#include <cstdint>
#include <optional>
#include <vector>
#include <opencv2/core.hpp>

#include "glassfuse/depth_image.hpp"
#include "glassfuse/map/camera_motion.hpp"
#include "glassfuse/map/camera_pose.hpp"
#include "glassfuse/map/map_parameters.hpp"
#include "glassfuse/map/pane_map.hpp"
#include "glassfuse/map/wall_openings.hpp"
#include "glassfuse/pixel_bounds.hpp"
#include "glassfuse/pipeline.hpp"

namespace glassfuse {

// What the stage did with one frame.
enum class MapFrameStatus { kDisabled, kNoPose, kUsed };
const char* map_frame_status_name(MapFrameStatus status);

struct MapFrameStats {
  MapFrameStatus status = MapFrameStatus::kDisabled;
  int observations = 0;      // speckle detections integrated
  int panes_drawn = 0;       // confirmed panes with pixels in view
  int openings = 0;          // openings found in the walls of confirmed panes (each also observed)
  int openings_heard_through = 0;  // enclosed openings not filled: the sonar's echo came from beyond them
  int panes_heard_past = 0;  // confirmed panes in view not drawn: the sonar, facing them, heard beyond
  int detections_retracted = 0;  // speckle detections of a refuted pane's diffuse thing, taken back
  uint32_t retracted_pixels = 0;  // pixels those detections had filled, no longer glass
  uint32_t filled_pixels = 0;  // pixels the map added to the mask
  double elapsed_us = 0;
};

class MapStage {
 public:
  explicit MapStage(const MapParams& params = {});
  // Takes effect from the next frame; the map survives. `params.reset` clears it.
  void set_parameters(const MapParams& params);

  // `filtered_metres` is Pipeline::filtered_metres() of the same frame; `pose` the camera's pose at
  // the frame's stamp (nullopt: missing or stale). Returns `result` itself when the map is off, has
  // no pose or adds nothing; otherwise the stage's own copy with the map's fill, valid until the
  // next call. Throws InputError if the metric image does not match the result's size.
  // A speckle detection at a refuted pane's spot (a diffuse thing, docs/map.md) is taken back: its
  // pixels leave the mask and get `unfiltered_metres` (Pipeline::unfiltered_metres() of the frame)
  // again; without it, filtered_metres (then a return the sonar filter removed stays "none").
  const PipelineResult& apply(const PipelineResult& result, const cv::Mat& filtered_metres,
                              const CameraIntrinsics& intrinsics, int64_t stamp_ns,
                              const std::optional<CameraPose>& pose, const cv::Mat& unfiltered_metres = cv::Mat());
  // The same fill written into `result` itself: no copy of the images (0.9 MB at VGA) whenever a
  // pane is in view. For a caller that has no further use for the speckle-only result (the node,
  // on Pipeline::last_result()). Same errors as apply(); `result` is untouched when it throws.
  void apply_in_place(PipelineResult& result, const cv::Mat& filtered_metres, const CameraIntrinsics& intrinsics,
                      int64_t stamp_ns, const std::optional<CameraPose>& pose,
                      const cv::Mat& unfiltered_metres = cv::Mat());

  const MapFrameStats& last_frame() const { return stats_; }
  const PaneMap& map() const { return map_; }
  void clear() {
    map_.clear();
    motion_.clear();
  }
  // Replaces the map with an earlier flight's confirmed panes (PaneMap::load_prior): drawn from
  // this frame on, merged with new observations and dropped by contradiction like any pane.
  // `map.reset` clears them with the rest. The caller reads the file (io::read_map_file).
  size_t load_prior(const std::vector<PriorPane>& panes) { return map_.load_prior(panes); }

 private:
  struct View;  // a pane transformed into the frame
  // Both paths: draws into `target`, or (null) into a copy of `result` made when a pane is in view.
  const PipelineResult* run(const PipelineResult& result, PipelineResult* target, const cv::Mat& filtered_metres,
                            const CameraIntrinsics& intrinsics, int64_t stamp_ns, const std::optional<CameraPose>& pose,
                            const cv::Mat& unfiltered_metres);
  // Takes the detections in retracted_ out of `target`: mask cleared, depth from `raw_metres`.
  void retract(PipelineResult& target, const cv::Mat& raw_metres);
  void observe(const PipelineResult& result, const CameraIntrinsics& k, const CameraPose& pose, int64_t stamp_ns);
  bool project(const MapPane& pane, const Eigen::Matrix3d& world_to_camera, const Eigen::Vector3d& position,
               const CameraIntrinsics& k, cv::Size size, View& view) const;
  bool heard_past(const View& view, const PipelineResult& result, const CameraIntrinsics& k) const;
  // The frame's sonar range moved to the frame's stamp for a plane with camera-frame `normal`: the
  // reading is up to sonar.max_age_s old, and the drone closed on (or left) the plane since.
  double sonar_range_at_frame(const PipelineResult& result, const Eigen::Vector3d& normal) const;
  template <class T>
  void draw(const View& view, const CameraIntrinsics& k, PipelineResult& out, int& drawn, int& blocked,
            GlassDetection& detection);
  struct Tally {  // what a plane's fill did in one frame
    int drawn = 0, blocked = 0;
    uint32_t filled = 0;
    PixelBounds bounds;
  };
  // The fill rule on pixels from..to of row y, for the plane normal . X = offset (camera frame),
  // judged by the returns in `metric` (m, 0 = none); depths stepped from pixel `origin` <= from.
  template <class T>
  void fill(const cv::Mat& metric, const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k,
            PipelineResult& out, int y, int origin, int from, int to, Tally& tally);
  // The detection a plane's fill reports (source kMap).
  static void describe(const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k, const Tally& tally,
                       GlassDetection& detection);
  template <class T>
  void fill_opening(const WallOpening& opening, const Eigen::Vector3d& normal, double offset, const CameraIntrinsics& k,
                    PipelineResult& out, GlassDetection& detection);
  // Finds, observes and fills the openings of the confirmed panes' walls; copies `result` into
  // out_ (and points `target` there) when the first one is filled and `target` is null.
  void fill_openings(const PipelineResult& result, PipelineResult*& target, const CameraIntrinsics& k,
                     const CameraPose& pose, int64_t stamp_ns);

  MapParams params_;
  PaneMap map_;
  CameraMotion motion_;
  Eigen::Vector3d camera_velocity_ = Eigen::Vector3d::Zero();  // this frame's, m/s, camera frame; zero: unknown
  MapFrameStats stats_;
  PipelineResult out_;
  const cv::Mat* metric_ = nullptr;
  std::vector<std::pair<size_t, uint32_t>> sightings_;  // this frame's detections (indices) and the panes they joined (observed)
  std::vector<size_t> retracted_;  // this frame's detections (indices) of things the test finds diffuse
  std::vector<cv::Rect> kept_regions_;  // retract's scratch: the regions of the detections kept
  std::vector<Eigen::Vector3d> outline_;
  std::vector<Eigen::Vector2d> polygon_px_;
  std::vector<float> row_depth_;    // draw's scratch: one row span's depths
  std::vector<double> edge_slope_;  // draw's scratch: dx/dy of the polygon's edges
  WallOpeningFinder opening_finder_;
  cv::Mat wall_metres_;   // fill_openings' scratch: the frame's returns before the sonar filter, m
  cv::Mat wall_samples_;  // one depth per opening cell: the return, or minus the glass's depth
  std::vector<uint32_t> in_view_;   // confirmed panes with pixels in view this frame
  std::vector<std::pair<Eigen::Vector3d, double>> walls_;  // fill_openings' scratch: distinct planes in view
  std::vector<PaneBand> wall_panes_;  // fill_openings' scratch: one wall's confirmed panes
};

}  // namespace glassfuse
