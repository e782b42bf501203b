// `glassfuse param list|get|set|describe`: the node's parameters over its request/reply topics.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "dds_options.hpp"
#include "glassfuse/components/parameter_client.hpp"
#include "glassfuse/components/parameter_messages.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/io/parameter_file.hpp"

namespace glassfuse::cli {

namespace {

struct ParamOptions {
  DdsOptions dds;
  std::string node = "/glassfuse";
  double timeout_s = 5;
  std::vector<std::string> names;
  std::string value;
  std::vector<std::string> assignments;
};

std::string show(const msg::ParameterValue& value) {
  const auto v = param_messages::from_message(value);
  return v ? to_string(*v) : "(not set)";
}

const char* type_name(uint8_t type) {
  switch (type) {
    case msg::PARAMETER_BOOL: return "bool";
    case msg::PARAMETER_INTEGER: return "integer";
    case msg::PARAMETER_DOUBLE: return "double";
    case msg::PARAMETER_STRING: return "string";
    default: return "not set";
  }
}

template <class Call>
void with_client(const ParamOptions& o, Call call) {
  dds::Participant participant(o.dds.transport("glassfuse_param"));
  ParameterClient client(participant, o.node, ComponentParameters{}, o.dds.node_namespace);
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000));
  if (!client.wait_for_service(timeout)) {
    std::cerr << "param: no parameter service found within " << o.timeout_s << " s (domain " << o.dds.domain << ")\n";
    throw CLI::RuntimeError(1);
  }
  const msg::ParameterReply reply = call(client, timeout);
  if (!reply.successful()) {
    std::cerr << "param: " << reply.node() << " refused: " << reply.reason() << "\n";
    throw CLI::RuntimeError(1);
  }
}

CLI::App* sub(CLI::App& parent, const char* name, const char* help, const std::shared_ptr<ParamOptions>& o) {
  auto* cmd = parent.add_subcommand(name, help);
  o->dds.add_to(*cmd);
  cmd->add_option("--node", o->node, "Node's fully qualified name")->capture_default_str();
  cmd->add_option("--timeout", o->timeout_s, "Seconds to wait for the node")->check(CLI::PositiveNumber)->capture_default_str();
  return cmd;
}

}  // namespace

void add_param_command(CLI::App& app) {
  auto* param = app.add_subcommand("param", "List, get, set or describe a running node's parameters");
  param->require_subcommand(1);
  auto o = std::make_shared<ParamOptions>();

  auto* list = sub(*param, "list", "Names of the node's parameters (optionally under prefixes)", o);
  list->add_option("prefixes", o->names, "Prefixes such as 'speckle' or 'sonar'");
  list->callback([o] {
    with_client(*o, [&](ParameterClient& c, auto timeout) {
      auto reply = c.list(o->names, timeout);
      for (const auto& n : reply.names()) std::cout << n << "\n";
      return reply;
    });
  });

  auto* get = sub(*param, "get", "Current values", o);
  get->add_option("names", o->names, "Parameter names")->required();
  get->callback([o] {
    with_client(*o, [&](ParameterClient& c, auto timeout) {
      auto reply = c.get(o->names, timeout);
      // A refused get (an unknown name) prints only the refusal, not "(not set)" for every name.
      if (reply.successful()) {
        for (const auto& p : reply.parameters()) std::cout << p.name() << " = " << show(p.value()) << "\n";
      }
      return reply;
    });
  });

  auto* set = sub(*param, "set", "Set NAME VALUE, or several NAME=VALUE as one atomic batch", o);
  set->add_option("assignments", o->assignments, "NAME VALUE, or NAME=VALUE ...")->required();
  set->callback([o] {
    // Values are typed as in --set and parameter files (a YAML scalar: true, 3, 0.5, preset2).
    std::vector<ParameterAssignment> batch;
    if (o->assignments.size() == 2 && o->assignments[0].find('=') == std::string::npos) {
      batch.push_back(io::parse_assignment(o->assignments[0] + "=" + o->assignments[1]));
    } else {
      for (const auto& text : o->assignments) {
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0) throw CLI::ValidationError("param set", "expected NAME=VALUE, got '" + text + "'");
        batch.push_back(io::parse_assignment(text));
      }
    }
    with_client(*o, [&](ParameterClient& c, auto timeout) {
      auto reply = c.set(batch, timeout);
      if (reply.successful()) {
        std::cout << "set " << reply.parameters().size() << " parameter(s) changed\n";
        for (const auto& p : reply.parameters()) std::cout << "  " << p.name() << " = " << show(p.value()) << "\n";
      }
      return reply;
    });
  });

  auto* describe = sub(*param, "describe", "Type, range, read-only flag and description", o);
  describe->add_option("names", o->names, "Parameter names or prefixes (default: all)");
  describe->callback([o] {
    with_client(*o, [&](ParameterClient& c, auto timeout) {
      auto reply = c.describe(o->names, timeout);
      if (!reply.successful()) return reply;
      for (const auto& d : reply.descriptors()) {
        std::printf("%-28s %-7s", d.name().c_str(), type_name(d.type()));
        if (d.has_range()) std::printf(" [%g, %g]%s", d.from_value(), d.to_value(), d.step() > 0 ? " step 1" : "");
        if (!d.additional_constraints().empty()) std::printf(" %s", d.additional_constraints().c_str());
        if (d.read_only()) std::printf(" read-only");
        std::printf("\n    %s\n", d.description().c_str());
      }
      return reply;
    });
  });
}

}  // namespace glassfuse::cli
