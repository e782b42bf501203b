#include "glassfuse/sim/simulator.hpp"

#include "glassfuse/sim/speckle.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace glassfuse::sim {

namespace {

// Independent, reproducible streams per (seed, purpose, index).
std::mt19937_64 stream(uint64_t seed, uint64_t purpose, uint64_t index) {
  std::seed_seq sequence{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                         static_cast<uint32_t>(purpose), static_cast<uint32_t>(index), static_cast<uint32_t>(index >> 32)};
  return std::mt19937_64(sequence);
}

constexpr uint64_t kFrameNoise = 1, kJitter = 2, kSonar = 3, kOdometry = 4;


}  // namespace

Simulator::Simulator(const Scenario& scenario) : scenario_(scenario), geometry_(scenario.objects) {
  if (scenario.keyframes.empty()) throw std::invalid_argument("scenario '" + scenario.name + "' has no keyframes");
  const auto& c = scenario.camera;
  intrinsics_.fx = (c.width / 2.0) / std::tan(c.hfov_deg / 2.0 * M_PI / 180.0);
  intrinsics_.fy = (c.height / 2.0) / std::tan(c.vfov_deg / 2.0 * M_PI / 180.0);
  intrinsics_.cx = (c.width - 1) / 2.0;
  intrinsics_.cy = (c.height - 1) / 2.0;
}

int64_t Simulator::frame_stamp_ns(int index) const {
  return scenario_.start_stamp_ns + static_cast<int64_t>(std::llround(index * 1e9 / scenario_.rate_hz));
}

Pose Simulator::pose_at(double t_s, uint64_t jitter_key) const {
  const auto& keys = scenario_.keyframes;
  Keyframe k = keys.front();
  if (t_s >= keys.back().t_s) {
    k = keys.back();
  } else {
    for (size_t i = 1; i < keys.size(); ++i) {
      if (t_s < keys[i].t_s) {
        const Keyframe& a = keys[i - 1];
        const Keyframe& b = keys[i];
        const double s = b.t_s > a.t_s ? std::clamp((t_s - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0) : 0.0;
        k.position = a.position + s * (b.position - a.position);
        k.yaw_deg = a.yaw_deg + s * (b.yaw_deg - a.yaw_deg);
        k.pitch_deg = a.pitch_deg + s * (b.pitch_deg - a.pitch_deg);
        k.roll_deg = a.roll_deg + s * (b.roll_deg - a.roll_deg);
        break;
      }
    }
  }
  const Jitter& j = scenario_.jitter;
  if (j.position_m > 0 || j.yaw_deg > 0 || j.pitch_deg > 0 || j.roll_deg > 0) {
    auto random = stream(scenario_.seed, kJitter, jitter_key);
    std::normal_distribution<double> unit(0.0, 1.0);
    k.position += j.position_m * Eigen::Vector3d(unit(random), unit(random), unit(random));
    k.yaw_deg += j.yaw_deg * unit(random);
    k.pitch_deg += j.pitch_deg * unit(random);
    // Drawn after the others, and only when asked for, so that existing scenes keep their jitter.
    if (j.roll_deg > 0) k.roll_deg += j.roll_deg * unit(random);
  }
  return {k.position, rotation(k.yaw_deg, k.pitch_deg, k.roll_deg)};
}

SimulatedFrame Simulator::render(int index) const {
  const auto& cam = scenario_.camera;
  const auto& tof = scenario_.tof;
  const double t_s = index / scenario_.rate_hz;
  const Pose pose = pose_at(t_s, static_cast<uint64_t>(index));
  auto random = stream(scenario_.seed, kFrameNoise, static_cast<uint64_t>(index));
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  SimulatedFrame frame;
  frame.stamp_ns = frame_stamp_ns(index);
  cv::Mat clean(cam.height, cam.width, CV_64FC1, cv::Scalar(0));   // ToF return before noise, m
  cv::Mat first_glass(cam.height, cam.width, CV_32SC1, cv::Scalar(-1));  // glass rectangle hit first
  cv::Mat glass_depth(cam.height, cam.width, CV_64FC1, cv::Scalar(0));
  cv::Mat first_solid(cam.height, cam.width, CV_32SC1, cv::Scalar(-1));  // first non-glass surface, through glass
  cv::Mat solid_depth(cam.height, cam.width, CV_64FC1, cv::Scalar(0));
  frame.gt_mask = cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
  frame.gt_depth_mm = cv::Mat(cam.height, cam.width, CV_16UC1, cv::Scalar(0));
  const double grazing_cos = std::cos(tof.grazing_deg * M_PI / 180.0);
  // The physical model decides validity by amplitude, not by a range cut: it takes every return.
  const bool physical = scenario_.sensor.kind == SensorModelKind::kPhysical;
  const ToFSensorModel& sensor = scenario_.sensor;
  std::vector<PixelReturn> pixel_returns;
  std::vector<MultipathPatch> patches;
  if (physical) pixel_returns.resize(static_cast<size_t>(cam.width) * static_cast<size_t>(cam.height));
  const int cell = std::max(1, sensor.multipath_cell_px);
  auto record = [&](int u, int v, const Eigen::Vector3d& ray, const Eigen::Vector3d& d, const Hit& hit, double albedo) {
    PixelReturn& p = pixel_returns[static_cast<size_t>(v) * static_cast<size_t>(cam.width) + static_cast<size_t>(u)];
    p.depth_m = hit.t;
    p.range_m = hit.t * d.norm();
    p.cos_incidence = std::abs(hit.normal.dot(d)) / d.norm();
    p.albedo = albedo;
    if (sensor.multipath_strength > 0 && u % cell == cell / 2 && v % cell == cell / 2) {
      Eigen::Vector3d normal = pose.rotation.transpose() * hit.normal;
      const Eigen::Vector3d point = hit.t * ray;
      if (normal.dot(point) > 0) normal = -normal;
      patches.push_back({u / cell, v / cell, point, normal, albedo});
    }
  };
  const double range_cut = physical ? 65.0 : tof.max_range_m;
  const double behind_cut = physical ? 65.0 : tof.glass_transmit_range_m;

  auto returns = [&](const Hit& hit, const Eigen::Vector3d& d, double max_range) {
    const double incidence = std::abs(hit.normal.dot(d)) / d.norm();
    return hit.t >= tof.min_range_m && hit.t <= max_range && incidence >= grazing_cos;
  };
  auto material = [&](const Hit& hit) { return geometry_.primitives()[static_cast<size_t>(hit.object)].object.material; };

  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - intrinsics_.cx) / intrinsics_.fx, (v - intrinsics_.cy) / intrinsics_.fy, 1.0);
      const Eigen::Vector3d d = pose.rotation * ray;  // t along d is the camera depth z
      Hit hit;
      if (!geometry_.intersect(pose.position, d, 1e-6, false, hit)) continue;
      const bool glass = material(hit) == Material::kGlass && !hit.sticker;
      if (hit.t <= 65.0) frame.gt_depth_mm.at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(hit.t * 1000.0));
      if (!glass) {
        first_solid.at<int>(v, u) = hit.object;
        solid_depth.at<double>(v, u) = hit.t;
        // A mirror sends the illuminator's light away except at its spot: no diffuse return.
        if (material(hit) != Material::kMirror && returns(hit, d, range_cut)) {
          clean.at<double>(v, u) = hit.t;
          if (physical) record(u, v, ray, d, hit, sensor.diffuse_albedo);
        }
        continue;
      }
      if (hit.t <= tof.max_range_m) frame.gt_mask.at<uint8_t>(v, u) = 255;
      first_glass.at<int>(v, u) = hit.object;
      glass_depth.at<double>(v, u) = hit.t;
      // Glass transmits: what lies behind shows through, within a shorter range.
      Hit behind;
      if (geometry_.intersect(pose.position, d, hit.t + 1e-6, true, behind)) {
        first_solid.at<int>(v, u) = behind.object;
        solid_depth.at<double>(v, u) = behind.t;
        if (material(behind) != Material::kMirror && returns(behind, d, behind_cut)) {
          clean.at<double>(v, u) = behind.t;
          // Through the pane twice (panes behind it are not counted: the first one dominates).
          if (physical) {
            record(u, v, ray, d, behind, sensor.diffuse_albedo * sensor.glass_transmittance * sensor.glass_transmittance);
          }
        }
      }
    }
  }
  if (physical) {
    const std::vector<DrawnSpot> spots =
        render_physical(pose, pixel_returns, patches, first_glass, first_solid, random, frame);
    frame.truth = frame_truth(index, pose, first_glass, frame.gt_mask, spots);
    return frame;
  }
  const std::vector<DrawnSpot> spots =
      draw_specular_spots(pose, first_glass, glass_depth, first_solid, solid_depth, random, clean, frame);
  frame.truth = frame_truth(index, pose, first_glass, frame.gt_mask, spots);

  // Sensor noise, mixed pixels at depth edges and random dropouts, then millimetres.
  frame.depth_mm = cv::Mat(cam.height, cam.width, CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      double z = clean.at<double>(v, u);
      if (z <= 0) continue;
      if (uniform(random) < tof.dropout_probability) continue;
      // A pixel straddling an edge averages the two surfaces (a "flying pixel").
      const int un = std::min(u + 1, cam.width - 1), vn = std::min(v + 1, cam.height - 1);
      for (const double neighbour : {clean.at<double>(v, un), clean.at<double>(vn, u)}) {
        if (neighbour > 0 && std::abs(neighbour - z) > tof.mixed_edge_m && uniform(random) < tof.mixed_pixel_probability) {
          z = 0.5 * (z + neighbour);
          break;
        }
      }
      z += (tof.noise_a_m + tof.noise_b_per_m * z * z) * unit(random);
      if (z > 0 && z < 65.0) frame.depth_mm.at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(z * 1000.0));
    }
  }
  return frame;
}

std::vector<Simulator::SpotGeometry> Simulator::spot_geometry(const Pose& pose, double max_range_m) const {
  const auto& spk = scenario_.speckle;
  std::vector<SpotGeometry> spots(geometry_.primitives().size());
  // The illuminator sits beside the lens; the camera sees its mirror image at the mirror point.
  const Eigen::Vector3d illuminator = pose.position + spk.illuminator_offset_m * pose.rotation.col(0);
  for (size_t i = 0; i < geometry_.primitives().size(); ++i) {
    const Primitive& p = geometry_.primitives()[i];
    const bool pane = p.object.material == Material::kGlass, mirror = p.object.material == Material::kMirror;
    if ((!pane && !mirror) || p.object.kind != SceneObject::Kind::kRectangle) continue;
    const Eigen::Vector3d n = p.axes.col(2);
    const double distance = std::abs(n.dot(p.object.centre - pose.position));
    if (distance > max_range_m || distance < scenario_.tof.min_range_m) continue;
    const Eigen::Vector3d point = mirror_point(pose.position, illuminator, p.object.centre, n);
    const Eigen::Vector2d local = geometry_.local(static_cast<int>(i), point);
    if (!geometry_.inside(static_cast<int>(i), local) || geometry_.on_sticker(static_cast<int>(i), local)) continue;
    const Eigen::Vector3d in_camera = pose.rotation.transpose() * (point - pose.position);
    if (in_camera.z() <= 0) continue;
    SpotGeometry& spot = spots[i];
    spot.exists = true;
    spot.pane = pane;
    spot.u = intrinsics_.fx * in_camera.x() / in_camera.z() + intrinsics_.cx;
    spot.v = intrinsics_.fy * in_camera.y() / in_camera.z() + intrinsics_.cy;
    spot.distance_m = distance;
    spot.range_m = in_camera.norm();
    spot.depth_m = in_camera.z();
    spot.reflectance = pane ? spk.glass_reflectance : p.object.reflectance;
    if (mirror) {
      // Seen through a pane, the light crosses it twice: (1 - R)^2 of it is left.
      Hit hit;
      const Eigen::Vector3d to_point = point - pose.position;
      if (geometry_.intersect(pose.position, to_point, 1e-9, false, hit) && hit.t < 1.0 - 1e-9 &&
          geometry_.primitives()[static_cast<size_t>(hit.object)].object.material == Material::kGlass) {
        spot.reflectance *= (1.0 - spk.glass_reflectance) * (1.0 - spk.glass_reflectance);
      }
    }
    spot.off_axis_rad = std::acos(std::clamp(in_camera.z() / in_camera.norm(), -1.0, 1.0));
  }
  return spots;
}

std::vector<Simulator::DrawnSpot> Simulator::draw_specular_spots(const Pose& pose, const cv::Mat& first_glass,
                                                                 const cv::Mat& glass_depth, const cv::Mat& first_solid,
                                                                 const cv::Mat& solid_depth, std::mt19937_64& random,
                                                                 cv::Mat& clean, SimulatedFrame& frame) const {
  const auto& spk = scenario_.speckle;
  const auto& cam = scenario_.camera;
  const std::vector<SpotGeometry> geometry = spot_geometry(pose, spk.max_range_m);
  std::vector<DrawnSpot> spots(geometry.size());
  for (size_t i = 0; i < geometry.size(); ++i) {
    const SpotGeometry& g = geometry[i];
    if (!g.exists) continue;
    DrawnSpot& spot = spots[i];
    spot.u = g.u;
    spot.v = g.v;
    spot.shape = speckle_shape(spk, g.distance_m, g.off_axis_rad, g.reflectance);
    // The spot exists if any of it falls into the image (its centre may lie just outside).
    const double reach = 1.5 * spot.shape.radius_px;
    if (spot.u < -reach || spot.u > cam.width - 1 + reach || spot.v < -reach || spot.v > cam.height - 1 + reach) continue;
    spot.pixels = g.pane ? draw_spot(spk, spot.shape, spot.u, spot.v, first_glass, static_cast<int>(i), glass_depth, clean, random)
                         : draw_spot(spk, spot.shape, spot.u, spot.v, first_solid, static_cast<int>(i), solid_depth, clean, random);
    spot.drawn = spot.pixels.valid > 0;
    count_spot(g, spot, frame);
  }
  return spots;
}

std::vector<Simulator::DrawnSpot> Simulator::render_physical(const Pose& pose, const std::vector<PixelReturn>& returns,
                                                             const std::vector<MultipathPatch>& patches,
                                                             const cv::Mat& first_glass, const cv::Mat& first_solid,
                                                             std::mt19937_64& random, SimulatedFrame& frame) const {
  const auto& cam = scenario_.camera;
  // No range cut: a spot too far away is simply too faint to show.
  const std::vector<SpotGeometry> geometry = spot_geometry(pose, 65.0);
  std::vector<SpecularSource> sources;
  for (size_t i = 0; i < geometry.size(); ++i) {
    const SpotGeometry& g = geometry[i];
    if (!g.exists) continue;
    // The lens sees the mirror point only if nothing opaque lies before it (panes let it through
    // to a mirror behind them); the radius law's spot is drawn on its surface's own pixels instead.
    const Eigen::Vector3d ray = pose.rotation * Eigen::Vector3d((g.u - intrinsics_.cx) / intrinsics_.fx,
                                                                (g.v - intrinsics_.cy) / intrinsics_.fy, 1.0);
    Hit hit;
    if (!geometry_.intersect(pose.position, ray, 1e-6, !g.pane, hit) || hit.object != static_cast<int>(i)) continue;
    sources.push_back({g.u, g.v, g.depth_m, g.range_m, g.reflectance, g.off_axis_rad});
    const double gap = scenario_.sensor.double_glazing_gap_m;
    if (g.pane && gap > 0) {
      // The second pane's spot: the same direction (the parallax of a 1 cm illuminator offset over
      // a few cm is a fraction of a pixel), farther by the gap along the normal, through the first.
      const double t = scenario_.sensor.glass_transmittance;
      // The spot lies on the pane's normal through the camera: the range grows by the gap, the depth by its z.
      sources.push_back({g.u, g.v, g.depth_m + gap * std::cos(g.off_axis_rad), g.range_m + gap, g.reflectance * t * t,
                         g.off_axis_rad});
    }
  }
  SensorImage image = form_sensor_image(scenario_.sensor, cam.width, cam.height, intrinsics_.fx, intrinsics_.fy,
                                        intrinsics_.cx, intrinsics_.cy, returns, sources, patches,
                                        scenario_.tof.dropout_probability, random);
  frame.depth_mm = image.depth_mm;
  frame.amplitude = image.amplitude;
  // The spot's truth is measured from the image: on its own surface's pixels, the returns at its
  // depth (the halo) and the saturated ones (the core); a nominal size no longer exists.
  std::vector<DrawnSpot> spots(geometry.size());
  for (size_t i = 0; i < geometry.size(); ++i) {
    const SpotGeometry& g = geometry[i];
    if (!g.exists) continue;
    DrawnSpot& spot = spots[i];
    spot.u = g.u;
    spot.v = g.v;
    const cv::Mat& owner = g.pane ? first_glass : first_solid;
    const double band = 0.05 + 0.02 * g.depth_m;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        if (owner.at<int>(v, u) != static_cast<int>(i)) continue;
        if (image.amplitude.at<uint16_t>(v, u) == 65535) {
          ++spot.pixels.saturated;
        } else if (const uint16_t z = image.depth_mm.at<uint16_t>(v, u); z > 0 && std::abs(z * 1e-3 - g.depth_m) <= band) {
          ++spot.pixels.valid;
        }
      }
    }
    spot.shape.radius_px = std::sqrt((spot.pixels.valid + spot.pixels.saturated) / M_PI);
    spot.shape.core_px = std::sqrt(spot.pixels.saturated / M_PI);
    spot.drawn = spot.pixels.valid + spot.pixels.saturated > 0;
    count_spot(g, spot, frame);
  }
  return spots;
}

FrameTruth Simulator::frame_truth(int index, const Pose& pose, const cv::Mat& first_glass, const cv::Mat& gt_mask,
                                  const std::vector<DrawnSpot>& spots) const {
  FrameTruth truth;
  truth.index = index;
  // The pane with the most ground-truth pixels (glass first along the ray, within the ToF's range).
  std::vector<int> pixels(geometry_.primitives().size(), 0);
  for (int v = 0; v < first_glass.rows; ++v) {
    const int* row = first_glass.ptr<int>(v);
    const uint8_t* truth_row = gt_mask.ptr<uint8_t>(v);
    for (int u = 0; u < first_glass.cols; ++u) {
      if (row[u] >= 0 && truth_row[u] != 0) ++pixels[static_cast<size_t>(row[u])];
    }
  }
  const auto best = std::max_element(pixels.begin(), pixels.end());
  if (best == pixels.end() || *best == 0) return truth;
  const size_t i = static_cast<size_t>(best - pixels.begin());
  const Primitive& p = geometry_.primitives()[i];
  truth.pane = p.object.name;
  truth.pane_object = static_cast<int>(i);
  truth.glass_pixels = *best;
  const Eigen::Vector3d n = p.axes.col(2);
  const double signed_distance = n.dot(p.object.centre - pose.position);
  truth.distance_m = std::abs(signed_distance);
  const Eigen::Vector3d towards = signed_distance >= 0 ? n : Eigen::Vector3d(-n);  // camera -> plane
  const Eigen::Vector3d in_camera = pose.rotation.transpose() * towards;
  truth.yaw_deg = std::atan2(in_camera.x(), in_camera.z()) * 180.0 / M_PI;
  truth.pitch_deg = std::atan2(-in_camera.y(), std::hypot(in_camera.x(), in_camera.z())) * 180.0 / M_PI;
  if (in_camera.z() > 1e-9) truth.axis_distance_m = truth.distance_m / in_camera.z();
  const DrawnSpot& spot = spots[i];
  truth.speckle = spot.drawn;
  if (spot.drawn) {
    truth.speckle_u = spot.u;
    truth.speckle_v = spot.v;
  }
  truth.speckle_radius_px = spot.shape.radius_px;
  truth.speckle_core_px = spot.shape.core_px;
  truth.speckle_valid_pixels = spot.pixels.valid;
  truth.speckle_saturated_pixels = spot.pixels.saturated;
  return truth;
}

double Simulator::sonar_range(const Pose& pose, uint64_t key) const {
  const auto& s = scenario_.sonar;
  auto random = stream(scenario_.seed, kSonar, key);
  std::normal_distribution<double> unit(0.0, 1.0);
  double best = std::numeric_limits<double>::infinity();
  const double echo_cos = std::cos(s.echo_angle_deg * M_PI / 180.0);
  // The beam as a centre ray and two rings of 8 rays (half and full half-angle).
  for (int ring = 0; ring <= 2; ++ring) {
    const double angle = s.half_angle_deg * M_PI / 180.0 * ring / 2.0;
    for (int k = 0; k < (ring == 0 ? 1 : 8); ++k) {
      const double phi = k * M_PI / 4.0;
      const Eigen::Vector3d ray(std::sin(angle) * std::cos(phi), std::sin(angle) * std::sin(phi), std::cos(angle));
      const Eigen::Vector3d d = pose.rotation * ray;
      Hit hit;
      if (!geometry_.intersect(pose.position, d, 1e-6, false, hit)) continue;
      if (std::abs(hit.normal.dot(d)) < echo_cos) continue;  // too oblique: the echo misses the sensor
      best = std::min(best, hit.t);  // |d| = 1: t is the range
    }
  }
  if (!std::isfinite(best)) return s.max_range_m;
  const double noisy = best + s.noise_m * unit(random);
  const double stepped = std::round(noisy / s.step_m) * s.step_m;
  return std::clamp(stepped, s.min_range_m, s.max_range_m);
}

std::vector<SonarSample> Simulator::sonar() const {
  std::vector<SonarSample> out;
  const double duration = scenario_.frames / scenario_.rate_hz;
  const double period = 1.0 / scenario_.sonar.rate_hz;
  // The sonar free-runs: its phase is not tied to the camera's.
  const double phase = 0.013;
  for (int k = 0;; ++k) {
    const double t = phase + k * period - period;  // one reading before the first frame
    if (t > duration) break;
    const int nearest_frame = std::clamp(static_cast<int>(std::lround(t * scenario_.rate_hz)), 0, scenario_.frames - 1);
    const Pose pose = pose_at(t, static_cast<uint64_t>(nearest_frame));
    out.push_back({scenario_.start_stamp_ns + static_cast<int64_t>(std::llround(t * 1e9)),
                   sonar_range(pose, static_cast<uint64_t>(k))});
  }
  return out;
}

std::vector<CameraPose> Simulator::odometry() const {
  const OdometryModel& m = scenario_.odometry;
  auto random = stream(scenario_.seed, kOdometry, 0);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double heading = std::uniform_real_distribution<double>(0.0, 2.0 * M_PI)(random);
  const Eigen::Vector3d drift_direction(std::cos(heading), 0.0, std::sin(heading));
  std::vector<CameraPose> out;
  double travelled = 0;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int i = 0; i < scenario_.frames; ++i) {
    const Pose truth = pose_at(i / scenario_.rate_hz, static_cast<uint64_t>(i));  // what render(i) sees
    if (i > 0) travelled += (truth.position - previous).norm();
    previous = truth.position;
    const Eigen::Matrix3d yaw_drift =
        Eigen::AngleAxisd(m.yaw_drift_deg_per_m * travelled * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d rotation_noise = m.noise_deg * M_PI / 180.0 * Eigen::Vector3d(unit(random), unit(random), unit(random));
    const Eigen::Vector3d position_noise = m.noise_m * Eigen::Vector3d(unit(random), unit(random), unit(random));
    Eigen::Matrix3d noise = Eigen::Matrix3d::Identity();
    if (rotation_noise.norm() > 0) noise = Eigen::AngleAxisd(rotation_noise.norm(), rotation_noise.normalized()).toRotationMatrix();
    CameraPose pose;
    pose.stamp_ns = frame_stamp_ns(i);
    pose.position = truth.position + m.drift_fraction * travelled * drift_direction + position_noise;
    pose.orientation = Eigen::Quaterniond(yaw_drift * truth.rotation * noise).normalized();
    out.push_back(pose);
  }
  return out;
}

}  // namespace glassfuse::sim
