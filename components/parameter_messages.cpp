#include "glassfuse/components/parameter_messages.hpp"

namespace glassfuse::param_messages {

msg::ParameterValue to_message(const ParameterValue& value) {
  msg::ParameterValue m;
  if (const auto* b = std::get_if<bool>(&value)) {
    m.type(msg::PARAMETER_BOOL);
    m.bool_value(*b);
  } else if (const auto* i = std::get_if<int64_t>(&value)) {
    m.type(msg::PARAMETER_INTEGER);
    m.integer_value(*i);
  } else if (const auto* d = std::get_if<double>(&value)) {
    m.type(msg::PARAMETER_DOUBLE);
    m.double_value(*d);
  } else {
    m.type(msg::PARAMETER_STRING);
    m.string_value(std::get<std::string>(value));
  }
  return m;
}

std::optional<ParameterValue> from_message(const msg::ParameterValue& value) {
  switch (value.type()) {
    case msg::PARAMETER_BOOL: return ParameterValue(value.bool_value());
    case msg::PARAMETER_INTEGER: return ParameterValue(static_cast<int64_t>(value.integer_value()));
    case msg::PARAMETER_DOUBLE: return ParameterValue(value.double_value());
    case msg::PARAMETER_STRING: return ParameterValue(value.string_value());
    default: return std::nullopt;
  }
}

msg::ParameterDescriptor to_message(const ParameterDescriptor& descriptor) {
  msg::ParameterDescriptor m;
  m.name(descriptor.name);
  switch (descriptor.type) {
    case ParameterType::kBool: m.type(msg::PARAMETER_BOOL); break;
    case ParameterType::kInteger: m.type(msg::PARAMETER_INTEGER); break;
    case ParameterType::kDouble: m.type(msg::PARAMETER_DOUBLE); break;
    case ParameterType::kString: m.type(msg::PARAMETER_STRING); break;
  }
  m.description(descriptor.description);
  std::string choices;
  for (const auto& c : descriptor.choices) choices += (choices.empty() ? "one of: " : ", ") + c;
  m.additional_constraints(choices);
  m.read_only(descriptor.read_only);
  m.has_range(descriptor.has_range);
  m.from_value(descriptor.min);
  m.to_value(descriptor.max);
  m.step(descriptor.step);
  return m;
}

}  // namespace glassfuse::param_messages
