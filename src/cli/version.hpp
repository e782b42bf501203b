#pragma once
// `glassfuse --version`: the project's version, the commit it was built from, and the Fast DDS and
// OpenCV it links (what a bug report needs first).
#include <string>

namespace glassfuse::cli {

std::string version_text();

}  // namespace glassfuse::cli
