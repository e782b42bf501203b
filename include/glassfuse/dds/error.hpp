#pragma once
#include <stdexcept>
#include <string>

namespace glassfuse::dds {

// Anything the middleware refuses: a missing profile, a participant that cannot be created.
class DdsError : public std::runtime_error {
 public:
  explicit DdsError(const std::string& what) : std::runtime_error("dds: " + what) {}
};

}  // namespace glassfuse::dds
