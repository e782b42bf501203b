#pragma once
// Parameter values and descriptors <-> their IDL messages (Parameter.idl), shared by the node's
// parameter service and the `glassfuse param` client.
#include <optional>
#include <string>

#include "Parameter.h"
#include "glassfuse/parameter_table.hpp"

namespace glassfuse::param_messages {

msg::ParameterValue to_message(const ParameterValue& value);
// nullopt for PARAMETER_NOT_SET or an unknown type byte.
std::optional<ParameterValue> from_message(const msg::ParameterValue& value);
msg::ParameterDescriptor to_message(const ParameterDescriptor& descriptor);

}  // namespace glassfuse::param_messages
