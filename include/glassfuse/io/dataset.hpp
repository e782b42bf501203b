#pragma once
// Dataset folders (docs/dataset.md): what the simulator writes and `process`, `eval` and `replay`
// read; and result folders, what `process` and `record` write and `eval` reads.
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "glassfuse/depth_image.hpp"
#include "glassfuse/io/bag_origin.hpp"
#include "glassfuse/map/camera_pose.hpp"

namespace glassfuse::io {

// A malformed dataset or result folder; the message names the file and, where it applies, the line.
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DatasetInfo {
  int width = 0, height = 0;   // 0 x 0: no camera (a sonar-only dataset has no `camera:` and no frames)
  CameraIntrinsics intrinsics;
  double depth_scale = 0.001;  // metres per unit of the depth PNGs
  double sonar_min_range = 0.15, sonar_max_range = 6.45, sonar_field_of_view = 0.35;
  // False: dataset.yaml has no `sonar:` (no sonar was recorded), and the limits above are only the
  // defaults a reader falls back to; DatasetWriter then writes no `sonar:` key.
  bool sonar_limits_known = true;
  BagOrigin bag;  // optional `bag:` (an imported dataset): topics, frame ids, radiation type
  bool has_camera() const { return width > 0; }
};

struct DatasetFrame {
  int64_t index = 0;     // >= 0 and unique within the dataset
  int64_t stamp_ns = 0;
  std::string depth;     // paths relative to the dataset folder
  std::string gt_mask;   // may be empty
  std::string gt_depth;  // optional extra column; may be empty
  std::string amplitude; // optional extra column: the ToF's amplitude / IR image; may be empty
};

struct SonarRow {
  int64_t stamp_ns = 0;
  double range_m = 0;
};

class Dataset {
 public:
  // Reads and checks dataset.yaml, frames.csv and sonar.csv (not the images: see load_*).
  static Dataset open(const std::string& dir);

  const DatasetInfo& info() const { return info_; }
  const std::vector<DatasetFrame>& frames() const { return frames_; }
  const std::vector<SonarRow>& sonar() const { return sonar_; }
  // DIR/poses.csv (optional; empty without it): the camera's pose in the world, stamp order.
  const std::vector<CameraPose>& poses() const { return poses_; }
  const std::string& dir() const { return dir_; }

  // The depth of frame i: CV_16UC1 mm when depth_scale is 0.001, else CV_32FC1 metres.
  cv::Mat load_depth(size_t i) const;
  cv::Mat load_gt_mask(size_t i) const;   // empty Mat if the frame has none
  cv::Mat load_gt_depth_mm(size_t i) const;  // empty Mat if the frame has none
  // The amplitude of frame i: CV_16UC1 of the depth's size, as the sensor gave it (not scaled);
  // empty Mat if the frame has none.
  cv::Mat load_amplitude(size_t i) const;
  SonarReading sonar_reading(const SonarRow& row) const;

 private:
  cv::Mat load_image(const std::string& relative, int type, const char* what) const;
  std::string dir_;
  DatasetInfo info_;
  std::vector<DatasetFrame> frames_;
  std::vector<SonarRow> sonar_;
  std::vector<CameraPose> poses_;
};

// Refuses (DatasetError) a dataset without depth frames for `command` (process, eval, replay, map,
// calibrate-speckle): a sonar-only import has nothing for them (docs/dataset.md).
void require_depth_frames(const Dataset& dataset, const std::string& command);

// Writes a dataset folder as frames arrive.
class DatasetWriter {
 public:
  DatasetWriter(const std::string& dir, const DatasetInfo& info);
  // `amplitude` (optional, CV_16UC1 of the depth's size) goes to amplitude/NNNNNN.png, and
  // frames.csv then has an `amplitude` column.
  void add_frame(int64_t index, int64_t stamp_ns, const cv::Mat& depth_mm, const cv::Mat& gt_mask, const cv::Mat& gt_depth_mm,
                 const cv::Mat& amplitude = cv::Mat());
  void add_sonar(int64_t stamp_ns, double range_m);
  void add_pose(const CameraPose& pose);
  // The bag's names, known in full only at the end of an import: close() rewrites dataset.yaml with them.
  void set_bag(const BagOrigin& bag);
  void close();  // writes frames.csv and sonar.csv, and poses.csv if there are poses

 private:
  std::string dir_;
  DatasetInfo info_;
  bool rewrite_info_ = false;
  std::vector<DatasetFrame> frames_;
  std::vector<SonarRow> sonar_;
  std::vector<CameraPose> poses_;
  bool has_amplitude_ = false;
};

struct ResultFrame {
  int64_t index = 0;
  int64_t stamp_ns = 0;
  std::string fused, mask;  // relative paths
  std::string source;       // optional: source/NNNNNN.png, 1 = speckle-filled, 2 = map-filled glass
  int detections = 0;
  uint32_t processing_us = 0;
  // A recording's own columns (docs/dataset.md): the message's seq (-1 if absent) and its run.
  int64_t seq = -1;
  int64_t run = 0;
  // The dataset frame this row scores: seq for a recording (replay sets it to the dataset index),
  // index otherwise.
  int64_t dataset_index() const { return seq >= 0 ? seq : index; }
};

// RESULT/frames.csv (index,stamp_ns,fused,mask,detections,processing_us[,source][,extra columns]),
// fused/, mask/ and, with source images, source/. Crash-safe: the folder appears whole (made under a
// temporary name, then renamed), every PNG is written under a temporary name and renamed, and only
// then is its row appended to frames.csv in one write. A folder left by kill -9 at any moment is a
// valid result folder missing at most the frame in flight.
class ResultWriter {
 public:
  // `dir` must not exist or be empty (see safe_paths.hpp); its parent folders are created.
  explicit ResultWriter(const std::string& dir, const std::vector<std::string>& extra_columns = {},
                        bool source_images = false);
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;
  // Files are named by `index` (NNNNNN.png); an index already written is refused, never overwritten.
  // `extra` holds one value per extra column; `source` (with source_images) is the frame's
  // glass-source image (source/NNNNNN.png), empty when the frame has none.
  void add(int64_t index, int64_t stamp_ns, const cv::Mat& fused_mm, const cv::Mat& mask, int detections,
           uint32_t processing_us, const std::vector<std::string>& extra = {}, const cv::Mat& source = cv::Mat());
  size_t rows() const;
  void close();  // nothing is buffered; releases the file

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::vector<ResultFrame> read_result(const std::string& dir);

// At least six digits: 000042.png; 64-bit indices keep all their digits.
std::string frame_file(int64_t index);

}  // namespace glassfuse::io
