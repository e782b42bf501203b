#include "glassfuse/tools/occupancy_build.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "glassfuse/io/atomic_file.hpp"
#include "glassfuse/io/scene_file.hpp"
#include "glassfuse/median.hpp"
#include "glassfuse/occupancy/map_figure.hpp"
#include "glassfuse/tools/evaluation.hpp"

namespace fs = std::filesystem;

namespace glassfuse::tools {

namespace {

cv::Mat to_metres(const cv::Mat& depth, double scale) {
  cv::Mat metres;
  depth.convertTo(metres, CV_32FC1, depth.type() == CV_32FC1 ? 1.0 : scale);
  return metres;
}

}  // namespace

OccupancyMaps build_occupancy_maps(const io::Dataset& dataset, const std::string& result_dir,
                                   const OccupancyBuildOptions& options, const Progress& progress) {
  if (dataset.poses().empty()) throw io::DatasetError(dataset.dir() + ": no poses.csv (a map needs the camera's poses)");
  OccupancyMaps maps(options.params);
  const auto results = result_by_index(result_dir);
  PoseHistory poses(dataset.poses().size());
  for (const auto& p : dataset.poses()) {
    poses.push(p);
    maps.trajectory.push_back(p.position);
  }
  std::optional<occupancy::SurfaceReference> reference;
  const fs::path scene = fs::path(dataset.dir()) / "scene.yaml";
  if (fs::exists(scene)) reference.emplace(io::read_scene(scene.string()), options.params.resolution_m);
  const auto& info = dataset.info();
  std::vector<double> integrate_us;
  const auto& frames = dataset.frames();
  for (size_t i = 0; i < frames.size(); ++i) {
    if (progress) progress(i + 1, frames.size());
    const auto pose = poses.at(frames[i].stamp_ns, static_cast<int64_t>(options.max_pose_age_s * 1e9));
    if (!pose) {
      ++maps.frames_without_pose;
      continue;
    }
    const auto found = results.find(frames[i].index);
    if (found == results.end()) {
      ++maps.frames_without_result;
      continue;
    }
    const cv::Mat raw = to_metres(dataset.load_depth(i), info.depth_scale);
    const cv::Mat fused = to_metres(read_png((fs::path(result_dir) / found->second.fused).string(), CV_16UC1), info.depth_scale);
    const cv::Mat mask = read_png((fs::path(result_dir) / found->second.mask).string(), CV_8UC1);
    if (fused.size() != raw.size() || mask.size() != raw.size()) {
      throw io::DatasetError(result_dir + ": frame " + std::to_string(frames[i].index) + " differs in size from the dataset's");
    }
    integrate_us.push_back(maps.baseline.integrate(raw, cv::Mat(), info.intrinsics, *pose).elapsed_us);
    maps.fused.integrate(fused, mask, info.intrinsics, *pose, raw);
    if (reference) reference->observe(info.intrinsics, info.width, info.height, *pose, options.params.max_range_m);
    ++maps.frames;
  }
  if (!integrate_us.empty()) {
    maps.median_integrate_us = median_in_place(integrate_us);
  }
  if (reference) {
    maps.baseline_score = reference->score(maps.baseline);
    maps.fused_score = reference->score(maps.fused);
  }
  return maps;
}

namespace {

void put_score(std::ostringstream& out, const char* name, const occupancy::MapScore& s) {
  out << name << ": {glass_cells: " << s.glass_cells << ", glass_covered: " << s.glass_covered
      << ", glass_coverage: " << s.glass_coverage() << ", opaque_cells: " << s.opaque_cells
      << ", opaque_covered: " << s.opaque_covered << ", opaque_coverage: " << s.opaque_coverage()
      << ", occupied: " << s.occupied << ", false_occupied: " << s.false_occupied
      << ", false_occupancy: " << s.false_occupancy() << "}\n";
}

void write_png(const fs::path& path, const cv::Mat& image) {
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes)) throw io::DatasetError(path.string() + ": cannot encode");
  io::write_file_atomically(path.string(), bytes.data(), bytes.size());
}

}  // namespace

void write_occupancy_outputs(const OccupancyMaps& maps, const std::string& out_dir, const OccupancyBuildOptions& options) {
  const fs::path out(out_dir);
  try {
    io::write_file_atomically((out / "baseline.bt").string(), maps.baseline.bt_file());
    io::write_file_atomically((out / "fused.bt").string(), maps.fused.bt_file());
    const std::vector<occupancy::FigurePanel> panels{{"raw depth (baseline)", maps.baseline.occupied_cells()},
                                                     {"fused depth (glassfuse)", maps.fused.occupied_cells()}};
    const double res = options.params.resolution_m;
    write_png(out / "top.png", occupancy::render_figure(panels, occupancy::FigureView::kTop, res, options.figure_pixels_per_cell,
                                                               maps.trajectory));
    write_png(out / "side.png", occupancy::render_figure(panels, occupancy::FigureView::kSide, res, options.figure_pixels_per_cell,
                                                                maps.trajectory));
    std::ostringstream yaml;
    yaml << "format: glassfuse-map-metrics\nversion: 1\nresolution_m: " << res << "\nmax_range_m: "
         << options.params.max_range_m << "\nstride: " << options.params.stride << "\nframes: " << maps.frames
         << "\nframes_without_pose: " << maps.frames_without_pose << "\nframes_without_result: "
         << maps.frames_without_result << "\nmedian_integrate_us: " << maps.median_integrate_us << "\n";
    if (maps.baseline_score) put_score(yaml, "baseline", *maps.baseline_score);
    if (maps.fused_score) put_score(yaml, "fused", *maps.fused_score);
    io::write_file_atomically((out / "map_metrics.yaml").string(), yaml.str());
  } catch (const std::runtime_error& e) {
    throw io::DatasetError(e.what());
  }
}

}  // namespace glassfuse::tools
