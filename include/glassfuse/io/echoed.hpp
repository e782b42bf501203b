#pragma once
// A value from outside quoted in an error message, cut to a length a terminal can show: a hostile
// file's 900 KB "header" or topic name must not become 900 KB on stderr.
#include <cstddef>
#include <string>

namespace glassfuse::io {

constexpr size_t kMaxEchoedChars = 200;

// `value` when it has at most kMaxEchoedChars bytes; else its first kMaxEchoedChars bytes followed by
// "... (N bytes)". Control characters (a NUL, an escape sequence) are shown as '?'.
std::string echoed(const std::string& value);

}  // namespace glassfuse::io
