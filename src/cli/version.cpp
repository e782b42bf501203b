#include "version.hpp"

#include <fastrtps/config.h>

#include <opencv2/core/version.hpp>

#include "glassfuse_git_describe.hpp"

namespace glassfuse::cli {

std::string version_text() {
  return std::string("glassfuse ") + GLASSFUSE_VERSION + " (git " + GLASSFUSE_GIT_DESCRIBE + ")\nFast DDS " +
         FASTRTPS_VERSION_STR + ", OpenCV " + CV_VERSION;
}

}  // namespace glassfuse::cli
