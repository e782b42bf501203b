#include "glassfuse/io/echoed.hpp"

namespace glassfuse::io {

std::string echoed(const std::string& value) {
  std::string out = value.substr(0, kMaxEchoedChars);
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = '?';  // a terminal must not interpret what a file said
  }
  if (value.size() > kMaxEchoedChars) out += "... (" + std::to_string(value.size()) + " bytes)";
  return out;
}

}  // namespace glassfuse::io
