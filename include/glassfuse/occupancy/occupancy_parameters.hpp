#pragma once
// How a depth frame becomes evidence in an occupancy octree (docs/mapping.md).
#include <string>

namespace glassfuse::occupancy {

struct OccupancyParams {
  double resolution_m = 0.05;  // leaf size
  double max_range_m = 4.0;    // the ToF's range: returns beyond it, and pixels without a return, only
                               // free space up to it (Euclidean range along the pixel's ray)
  int stride = 6;              // every stride-th pixel in x and y: at 4 m, 6 px of a VGA frame are 4 cm (< a cell)
  bool free_no_return = true;  // a pixel without a return frees its ray up to max_range_m
  // ...but only every no_return_stride-th pixel (a multiple of stride): a free ray to the full range
  // costs a cell update per cell of the view's frustum, whatever the stride (docs/mapping.md).
  int no_return_stride = 30;
  double prob_hit = 0.7;       // OctoMap's sensor model (its defaults)
  double prob_miss = 0.4;
  double clamp_min = 0.1192;
  double clamp_max = 0.971;
};

// Empty when valid, else what is wrong ("occupancy.stride: 0 must be >= 1").
std::string validate(const OccupancyParams& params);

}  // namespace glassfuse::occupancy
