#pragma once
#include <stdexcept>
#include <string>

namespace glassfuse {

// Why a frame was refused. The component counts rejections by this code.
enum class InputErrorCode {
  kEmptyImage,
  kUnsupportedEncoding,
  kSizeMismatch,
  kBadIntrinsics,
};

const char* input_error_name(InputErrorCode code);

class InputError : public std::invalid_argument {
 public:
  InputError(InputErrorCode code, const std::string& message)
      : std::invalid_argument(message), code_(code) {}
  InputErrorCode code() const { return code_; }

 private:
  InputErrorCode code_;
};

// A parameter value or a set of values that cannot be accepted; the message names the parameter.
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(const std::string& name, const std::string& message)
      : std::invalid_argument(name + ": " + message), name_(name) {}
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

}  // namespace glassfuse
