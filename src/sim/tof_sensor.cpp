#include "glassfuse/sim/tof_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace glassfuse::sim {

namespace {

// The scattering convolution runs on blocks of this many pixels a side: the tail is smooth, and
// the specular spots, where it is steep, are added at full resolution.
constexpr int kBlock = 4;

double cos_off_axis(double u, double v, double fx, double fy, double cx, double cy) {
  const double x = (u - cx) / fx, y = (v - cy) / fy;
  return 1.0 / std::sqrt(1.0 + x * x + y * y);
}

// The share of the tail inside radius r of its centre.
double tail_inside(const ToFSensorModel& m, double r) {
  const double q = r / m.scatter_core_px;
  return 1.0 - std::pow(1.0 + q * q, -(m.scatter_exponent - 2.0) / 2.0);
}

// Adds eta (T * field) to `out`, on blocks: the field summed per block, convolved with the tail
// sampled at block spacing, and interpolated back to pixels.
void add_scattered(const ToFSensorModel& m, const cv::Mat& field, cv::Mat& out) {
  const cv::Size coarse((field.cols + kBlock - 1) / kBlock, (field.rows + kBlock - 1) / kBlock);
  cv::Mat padded;
  cv::copyMakeBorder(field, padded, 0, coarse.height * kBlock - field.rows, 0, coarse.width * kBlock - field.cols,
                     cv::BORDER_CONSTANT, cv::Scalar::all(0));
  cv::Mat sums;
  cv::resize(padded, sums, coarse, 0, 0, cv::INTER_AREA);
  sums *= static_cast<double>(kBlock * kBlock);
  const int kx = coarse.width - 1, ky = coarse.height - 1;
  cv::Mat kernel(2 * ky + 1, 2 * kx + 1, CV_64FC1);
  for (int y = -ky; y <= ky; ++y) {
    for (int x = -kx; x <= kx; ++x) {
      kernel.at<double>(y + ky, x + kx) = scatter_tail(m, kBlock * std::hypot(x, y));
    }
  }
  // The block's own light: the tail over a disk of the block's area, shared by its pixels.
  kernel.at<double>(ky, kx) = tail_inside(m, kBlock / std::sqrt(M_PI)) / (kBlock * kBlock);
  cv::Mat scattered;
  cv::filter2D(sums, scattered, CV_64F, kernel, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
  cv::Mat fine;
  cv::resize(scattered, fine, padded.size(), 0, 0, cv::INTER_LINEAR);
  out += std::clamp(m.scatter_fraction, 0.0, 1.0) * fine(cv::Rect(0, 0, field.cols, field.rows));
}

// One-bounce multipath: light the illuminator puts on patch j, reflected diffusely onto patch i and
// from there to the camera, over the longer path r_j + s_ij + r_i (Fuchs 2010; no visibility test:
// the scenes are rooms, where the bounce that matters is the inside corner's).
cv::Mat multipath_field(const ToFSensorModel& m, const std::vector<MultipathPatch>& patches, double fx, double fy,
                        cv::Size cells) {
  cv::Mat field(cells, CV_64FC2, cv::Scalar::all(0));
  const double k = 2.0 * M_PI / m.ambiguity_range_m;
  for (const MultipathPatch& i : patches) {
    const double ri = i.point.norm();
    double re = 0, im = 0;
    for (const MultipathPatch& j : patches) {
      if (&i == &j) continue;
      const Eigen::Vector3d w = i.point - j.point;
      const double s2 = w.squaredNorm();
      if (s2 < 1e-6) continue;
      const double s = std::sqrt(s2);
      const double cos_j = j.normal.dot(w) / s, cos_i = -i.normal.dot(w) / s;
      if (cos_j <= 0 || cos_i <= 0) continue;
      const double rj = j.point.norm();
      const double lit_j = std::max(0.0, -j.normal.dot(j.point) / rj) / (rj * rj);  // E_j, per unit a1
      // Patch j's area: the cell's footprint at range r_j, over its incidence.
      const double area_j = (m.multipath_cell_px * rj) * (m.multipath_cell_px * rj) / (fx * fy) /
                            std::max(0.05, -j.normal.dot(j.point) / rj);
      const double irradiance = j.albedo * lit_j / M_PI * area_j * cos_j * cos_i / s2;
      const double phase = k * (rj + s + ri) / 2.0;
      re += irradiance * std::cos(phase);
      im += irradiance * std::sin(phase);
    }
    field.at<cv::Vec2d>(i.cell_y, i.cell_x) = cv::Vec2d(re, im) * m.multipath_strength;
  }
  return field;
}

}  // namespace

double scatter_tail(const ToFSensorModel& m, double r_px) {
  const double r0 = m.scatter_core_px, beta = m.scatter_exponent;
  const double q = r_px / r0;
  return (beta - 2.0) / (2.0 * M_PI * r0 * r0) * std::pow(1.0 + q * q, -beta / 2.0);
}

SensorImage form_sensor_image(const ToFSensorModel& m, int width, int height, double fx, double fy, double cx,
                              double cy, const std::vector<PixelReturn>& returns,
                              const std::vector<SpecularSource>& sources, const std::vector<MultipathPatch>& patches,
                              double dropout_probability, std::mt19937_64& random) {
  const double a1 = m.white_saturation_range_m * m.white_saturation_range_m;
  const double k = 2.0 * M_PI / m.ambiguity_range_m;
  const double eta = std::clamp(m.scatter_fraction, 0.0, 1.0);
  // The direct returns as phasors: amplitude a1 rho cos(incidence) cos^m(off axis) / r^2, phase of r.
  cv::Mat direct(height, width, CV_64FC2, cv::Scalar::all(0));
  cv::Mat albedo(height, width, CV_64FC1, cv::Scalar(0));
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const PixelReturn& p = returns[static_cast<size_t>(v) * static_cast<size_t>(width) + static_cast<size_t>(u)];
      if (p.range_m <= 0) continue;
      albedo.at<double>(v, u) = p.albedo;
      const double illumination = std::pow(cos_off_axis(u, v, fx, fy, cx, cy), m.relative_illumination_exponent);
      const double a = a1 * p.albedo * p.cos_incidence * illumination / (p.range_m * p.range_m);
      direct.at<cv::Vec2d>(v, u) = cv::Vec2d(a * std::cos(k * p.range_m), a * std::sin(k * p.range_m));
    }
  }
  // Multipath enters through the lens like the direct light: onto the surfaces of its cells.
  if (m.multipath_strength > 0 && !patches.empty() && m.multipath_cell_px > 0) {
    const cv::Size cells((width + m.multipath_cell_px - 1) / m.multipath_cell_px,
                         (height + m.multipath_cell_px - 1) / m.multipath_cell_px);
    cv::Mat coarse = multipath_field(m, patches, fx, fy, cells), fine;
    cv::resize(coarse, fine, cv::Size(cells.width * m.multipath_cell_px, cells.height * m.multipath_cell_px), 0, 0,
               cv::INTER_LINEAR);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const double rho = albedo.at<double>(v, u);
        if (rho > 0) direct.at<cv::Vec2d>(v, u) += a1 * rho * fine.at<cv::Vec2d>(v, u);
      }
    }
  }
  cv::Mat received;
  if (m.psf_core_sigma_px > 0) {
    cv::GaussianBlur(direct, received, cv::Size(0, 0), m.psf_core_sigma_px, m.psf_core_sigma_px, cv::BORDER_CONSTANT);
  } else {
    received = direct.clone();
  }
  if (eta > 0) {
    cv::Mat scattered(height, width, CV_64FC2, cv::Scalar::all(0));
    add_scattered(m, received, scattered);
    received = (1.0 - eta) * received + scattered;
  }
  // The specular spots at full resolution: a point of total power S (the illuminator mirrored at 2r,
  // pi R / (4 Omega_pixel) times a white pixel's at r) through the lens's core and tail.
  const double pixel_solid_angle = 1.0 / (fx * fy);
  for (const SpecularSource& s : sources) {
    if (s.range_m <= 0 || s.reflectance <= 0 || !(std::abs(s.u) < 1e6 && std::abs(s.v) < 1e6)) continue;
    const double power = a1 * M_PI * s.reflectance / (4.0 * pixel_solid_angle) *
                         std::pow(std::max(0.0, std::cos(s.off_axis_rad)), m.relative_illumination_exponent) /
                         (s.range_m * s.range_m);
    const double image_radius = fx * (m.illuminator_aperture_m / 2.0) / (2.0 * s.range_m);
    const double lobe = fx * std::tan(2.0 * m.specular_lobe_deg * M_PI / 180.0);
    const double sigma2 = m.psf_core_sigma_px * m.psf_core_sigma_px + image_radius * image_radius / 4.0 +
                          lobe * lobe + 1.0 / 12.0;  // + the pixel's own width
    // Out to where the tail falls to a thousandth of the threshold (the tail's power law).
    double reach = 4.0 * std::sqrt(sigma2);
    if (eta > 0) {
      const double level = 1e-3 * m.min_amplitude / (eta * power * (m.scatter_exponent - 2.0) /
                                                     (2.0 * M_PI * m.scatter_core_px * m.scatter_core_px));
      reach = std::max(reach, m.scatter_core_px * std::pow(level, -1.0 / m.scatter_exponent));
    }
    reach = std::min(reach, static_cast<double>(std::max(width, height)));
    const int u0 = std::max(0, static_cast<int>(std::floor(s.u - reach)));
    const int u1 = std::min(width - 1, static_cast<int>(std::ceil(s.u + reach)));
    const int v0 = std::max(0, static_cast<int>(std::floor(s.v - reach)));
    const int v1 = std::min(height - 1, static_cast<int>(std::ceil(s.v + reach)));
    const cv::Vec2d phasor(std::cos(k * s.range_m), std::sin(k * s.range_m));
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const double r2 = (u - s.u) * (u - s.u) + (v - s.v) * (v - s.v);
        const double weight = (1.0 - eta) * std::exp(-r2 / (2.0 * sigma2)) / (2.0 * M_PI * sigma2) +
                              (eta > 0 ? eta * scatter_tail(m, std::sqrt(r2)) : 0.0);
        received.at<cv::Vec2d>(v, u) += power * weight * phasor;
      }
    }
  }
  // The pixel: saturated, below threshold, or the depth of its phasor with shot noise.
  SensorImage image;
  image.depth_mm = cv::Mat(height, width, CV_16UC1, cv::Scalar(0));
  image.amplitude = cv::Mat(height, width, CV_16UC1, cv::Scalar(0));
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const cv::Vec2d c = received.at<cv::Vec2d>(v, u);
      const double a = std::hypot(c[0], c[1]);
      // sigma_r ~ sqrt(A + B) / A (Lange & Seitz 2001), depth_noise_ref_m on white at 1 m.
      const double sigma_r = a > 0 ? m.depth_noise_ref_m * std::sqrt((a + m.ambient) / (a1 + m.ambient)) * a1 / a : 0.0;
      const double measured = a * (1.0 + k * sigma_r * unit(random));  // sigma_A / A = sigma_phase
      if (m.saturation && measured + m.ambient >= 1.0) {
        image.amplitude.at<uint16_t>(v, u) = 65535;
        ++image.saturated_pixels;
        continue;
      }
      image.amplitude.at<uint16_t>(v, u) =
          static_cast<uint16_t>(std::clamp(std::lround(measured * 65535.0), 0L, 65534L));
      if (measured < m.min_amplitude || uniform(random) < dropout_probability) continue;
      double range = std::atan2(c[1], c[0]) / k;
      if (range < 0) range += m.ambiguity_range_m;
      range += sigma_r * unit(random);
      const double z = range * cos_off_axis(u, v, fx, fy, cx, cy);
      if (z > 0 && z < 65.0) image.depth_mm.at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(z * 1000.0));
    }
  }
  return image;
}

}  // namespace glassfuse::sim
