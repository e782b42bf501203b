#pragma once
// Diagnostics counters on one line for a status or summary: "superseded=3 no_pose=1", "-" if none.
#include <string>

#include "glassfuse/components/glass_fusion_component.hpp"

namespace glassfuse::cli {

inline std::string counters(const Counters& c) {
  std::string out;
  for (const auto& [reason, count] : c) out += (out.empty() ? "" : " ") + reason + "=" + std::to_string(count);
  return out.empty() ? "-" : out;
}

}  // namespace glassfuse::cli
