#pragma once
// Dataset folders (docs/dataset.md): what the simulator writes and `process`, `eval` and `replay`
// read; and result folders, what `process` and `record` write and `eval` reads.
#include <cstdint>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "glassfuse/depth_image.hpp"
#include "glassfuse/map/camera_pose.hpp"

namespace glassfuse::io {

// A malformed dataset or result folder; the message names the file and, where it applies, the line.
class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DatasetInfo {
  int width = 0, height = 0;
  CameraIntrinsics intrinsics;
  double depth_scale = 0.001;  // metres per unit of the depth PNGs
  double sonar_min_range = 0.15, sonar_max_range = 6.45, sonar_field_of_view = 0.35;
};

struct DatasetFrame {
  int index = 0;
  int64_t stamp_ns = 0;
  std::string depth;     // paths relative to the dataset folder
  std::string gt_mask;   // may be empty
  std::string gt_depth;  // optional extra column; may be empty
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
  SonarReading sonar_reading(const SonarRow& row) const;

 private:
  cv::Mat load_image(const std::string& relative, int type, const char* what) const;
  std::string dir_;
  DatasetInfo info_;
  std::vector<DatasetFrame> frames_;
  std::vector<SonarRow> sonar_;
  std::vector<CameraPose> poses_;
};

// Writes a dataset folder as frames arrive.
class DatasetWriter {
 public:
  DatasetWriter(const std::string& dir, const DatasetInfo& info);
  void add_frame(int index, int64_t stamp_ns, const cv::Mat& depth_mm, const cv::Mat& gt_mask, const cv::Mat& gt_depth_mm);
  void add_sonar(int64_t stamp_ns, double range_m);
  void add_pose(const CameraPose& pose);
  void close();  // writes frames.csv and sonar.csv, and poses.csv if there are poses

 private:
  std::string dir_;
  std::vector<DatasetFrame> frames_;
  std::vector<SonarRow> sonar_;
  std::vector<CameraPose> poses_;
};

struct ResultFrame {
  int index = 0;
  int64_t stamp_ns = 0;
  std::string fused, mask;  // relative paths
  std::string source;       // optional: source/NNNNNN.png, 1 = speckle-filled, 2 = map-filled glass
  int detections = 0;
  uint32_t processing_us = 0;
};

// RESULT/frames.csv (index,stamp_ns,fused,mask,detections,processing_us[,source]), fused/, mask/
// and, when sources are given, source/.
class ResultWriter {
 public:
  explicit ResultWriter(const std::string& dir);
  ~ResultWriter();
  void add(int index, int64_t stamp_ns, const cv::Mat& fused_mm, const cv::Mat& mask, int detections,
           uint32_t processing_us, const cv::Mat& source = cv::Mat());
  void close();

 private:
  std::string dir_;
  std::vector<ResultFrame> frames_;
  bool closed_ = false;
};

std::vector<ResultFrame> read_result(const std::string& dir);

// Six-digit frame names: 000042.png.
std::string frame_file(int index);

}  // namespace glassfuse::io
