#pragma once
// The physical ToF sensor model (docs/simulator.md, "The physical sensor model"): image formation of
// a continuous-wave ToF camera from the light each pixel receives. Every return is a phasor
// (amplitude, phase of its depth); the lens adds a core blur and a long-tailed scattering PSF to the
// complex image (Mure-Dubois & Hugli 2007, Kavli et al. 2008), one-bounce multipath adds light from
// other surfaces over longer paths, and the pixel then saturates at the full well, drops out below
// the validity threshold, or reads the depth of the summed phasor with shot-noise-limited noise
// (Lange & Seitz 2001). The speckle's size, saturated core and halo are outcomes of this, not inputs.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

namespace glassfuse::sim {

// Which model renders the ToF image: the radius law of issue 9 (SpeckleModel and TofModel's noise,
// kept for comparison with the rows measured on it), or this physical model.
enum class SensorModelKind { kRadiusLaw, kPhysical };

// Amplitudes are fractions of the full well at the nominal exposure (1 = saturation).
struct ToFSensorModel {
  SensorModelKind kind = SensorModelKind::kRadiusLaw;
  // Exposure: a white Lambertian surface facing the camera saturates at this distance (amplitude
  // a1 / r^2 with a1 = this^2). Auto-exposure moves it: 0.25 m is a close-range exposure.
  double white_saturation_range_m = 0.25;
  double diffuse_albedo = 0.6;          // opaque surfaces at 850-940 nm (painted walls 0.5-0.9)
  double min_amplitude = 5e-4;          // validity threshold: ~2 LSB of a 12-bit ADC over the full well
  double ambient = 0.02;                // ambient charge (indoor light), adds to saturation and noise
  bool saturation = true;               // false: no full well (an ideal sensor, for comparison)
  double depth_noise_ref_m = 0.003;     // depth sigma on a white surface 1 m away; 0 = noise off
  double ambiguity_range_m = 7.5;       // unambiguous range of the modulation (the phase wraps there)
  double relative_illumination_exponent = 4.0;  // illumination x vignetting ~ cos^m off the optical axis
  double glass_transmittance = 0.92;    // per pass through a pane (two surfaces, 4 % each)
  // Lens: a core blur (mixes phasors across depth edges: flying pixels) and a scattering tail.
  double psf_core_sigma_px = 0.6;       // 0 = off
  double scatter_fraction = 0.05;       // eta: share of the light the tail carries; 0 = off
  double scatter_core_px = 2.0;         // r0 of the tail (1 + (r / r0)^2)^(-beta / 2)
  double scatter_exponent = 3.0;        // beta > 2: veiling glare falls ~ r^-2 .. r^-3
  // The specular spot: the illuminator's aperture mirrored at 2d, widened by the pane's flatness.
  double illuminator_aperture_m = 0.004;
  double specular_lobe_deg = 0.05;      // sigma of the pane's surface slope (float glass: < 0.1 deg)
  // Double glazing: every pane is a sealed unit whose second pane lies this far behind the first
  // (0 = a single pane). Its reflection is a second spot at the larger range, seen through the
  // first pane twice: two returns of one pane (sealed units have 12-20 mm gaps; issue 25 asks 2-4 cm).
  double double_glazing_gap_m = 0;
  // One-bounce multipath between surfaces (inside corners), on cells of this many pixels; 0 = off.
  double multipath_strength = 1.0;
  int multipath_cell_px = 16;
};

// What the ray caster found along one pixel's ray, and the specular spots of the frame.
struct PixelReturn {
  double depth_m = 0;       // z of the surface returning light (0: none)
  double range_m = 0;       // distance along the ray
  double cos_incidence = 0; // of the ray on that surface
  double albedo = 0;        // diffuse reflectance x transmission through panes on the way (both passes)
};

struct SpecularSource {
  double u = 0, v = 0;       // centre in pixels
  double depth_m = 0;        // z of the mirror point
  double range_m = 0;        // camera to mirror point
  double reflectance = 0;    // of the surface (and the panes in front of it, both passes)
  double off_axis_rad = 0;   // the spot's angle off the optical axis
};

// One surface patch for multipath: where a cell's centre ray lands.
struct MultipathPatch {
  int cell_x = 0, cell_y = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // camera frame, m
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, towards the camera
  double albedo = 0;
};

struct SensorImage {
  cv::Mat depth_mm;   // CV_16UC1, 0 = invalid (no return, below threshold, saturated)
  cv::Mat amplitude;  // CV_16UC1, full well = 65535 (saturated pixels read 65535)
  int saturated_pixels = 0;
};

// fx, fy: the camera's focal lengths (px); cx, cy its centre. `returns` is row-major, one per pixel.
SensorImage form_sensor_image(const ToFSensorModel& model, int width, int height, double fx, double fy, double cx,
                              double cy, const std::vector<PixelReturn>& returns,
                              const std::vector<SpecularSource>& sources, const std::vector<MultipathPatch>& patches,
                              double dropout_probability, std::mt19937_64& random);

// The scattering tail's weight at radius r (px), normalised so that it sums to 1 over the plane.
double scatter_tail(const ToFSensorModel& model, double r_px);

}  // namespace glassfuse::sim
