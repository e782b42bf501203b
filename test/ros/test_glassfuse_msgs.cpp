// The ROS 2 package ros2/glassfuse_msgs is built by colcon, never by us, so nothing else notices when
// its .msg files drift from the IDL we compile (idl/ros2, fastddsgen -typeros2). A drift means ROS 2
// nodes and glassfuse disagree on the wire without any error. This test reads both sides from the
// source tree and compares them under rosidl's .msg -> IDL mapping, constant for constant and field
// for field, in order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace glassfuse::ros {
namespace {

constexpr char kPackage[] = "glassfuse_msgs";

// One member of the message, with its type written as the IDL writes it.
struct Member {
  std::string type;              // "float", "sequence<glassfuse_msgs::msg::GlassDetection>", ...
  std::string name;
  std::size_t array_length = 0;  // N of `T name[N]`; 0 when the member is not a fixed array
};

struct Constant {
  std::string type;  // IDL type, e.g. "octet"
  std::string name;
  long long value = 0;
};

struct MessageDefinition {
  std::vector<Constant> constants;
  std::vector<Member> members;
};

[[noreturn]] void refuse(const std::string& origin, int line_number, const std::string& line,
                         const std::string& reason) {
  throw std::runtime_error(origin + ":" + std::to_string(line_number) + ": " + reason + ": '" + line + "'");
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// rosidl's mapping as fastddsgen -typeros2 spells it. Types outside it (int16, char, wstring, ...) are
// refused rather than guessed: extend this table, checked against fastddsgen's output, to use them.
const std::map<std::string, std::string>& msg_to_idl_primitives() {
  static const std::map<std::string, std::string> table = {
      {"float32", "float"},         {"float64", "double"},
      {"uint8", "octet"},           {"byte", "octet"},
      {"int32", "long"},            {"uint32", "unsigned long"},
      {"int64", "long long"},       {"uint64", "unsigned long long"},
      {"bool", "boolean"},          {"string", "string"},
  };
  return table;
}

bool is_idl_primitive(const std::string& type) {
  for (const auto& [msg_type, idl_type] : msg_to_idl_primitives())
    if (idl_type == type) return true;
  return false;
}

bool is_idl_integer(const std::string& type) {
  return type == "octet" || type == "long" || type == "unsigned long" || type == "long long" ||
         type == "unsigned long long";
}

// ---- .msg ----------------------------------------------------------------------------------------

// `float32` -> `float`, `pkg/Type` -> `pkg::msg::Type`, a bare `Type` -> this package's; empty if the
// base type is none of these.
std::string idl_base_type(const std::string& msg_type) {
  static const std::regex qualified(R"(([a-z][a-z0-9_]*)/([A-Z][A-Za-z0-9]*))");
  static const std::regex bare(R"([A-Z][A-Za-z0-9]*)");
  const auto& primitives = msg_to_idl_primitives();
  if (const auto it = primitives.find(msg_type); it != primitives.end()) return it->second;
  std::smatch m;
  if (std::regex_match(msg_type, m, qualified)) return m[1].str() + "::msg::" + m[2].str();
  if (std::regex_match(msg_type, bare)) return std::string(kPackage) + "::msg::" + msg_type;
  return {};
}

MessageDefinition parse_msg(const std::string& text, const std::string& origin) {
  // Only `TYPE name` and `TYPE NAME=VALUE`: default values and bounded types (`string<=8`, `T[<=4]`)
  // have IDL forms we do not write, so they are refused like any other unreadable line.
  static const std::regex field(R"((\S+)\s+([a-z][a-z0-9_]*))");
  static const std::regex constant(R"((\S+)\s+([A-Z][A-Z0-9_]*)\s*=\s*(-?[0-9]+))");
  static const std::regex type_with_suffix(R"(([A-Za-z][A-Za-z0-9_/]*)(\[([0-9]*)\])?)");

  MessageDefinition definition;
  int line_number = 0;
  for (const auto& raw : lines_of(text)) {
    ++line_number;
    // No string constants are accepted, so a # always starts a comment.
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;

    std::smatch m;
    if (std::regex_match(line, m, constant)) {
      const std::string type = idl_base_type(m[1].str());
      if (!is_idl_integer(type)) refuse(origin, line_number, raw, "constant of a type that is not an integer");
      definition.constants.push_back({type, m[2].str(), std::stoll(m[3].str())});
      continue;
    }
    if (!std::regex_match(line, m, field)) refuse(origin, line_number, raw, "expected 'TYPE name' or 'TYPE NAME=VALUE'");
    const std::string msg_type = m[1].str();
    Member member;
    member.name = m[2].str();
    std::smatch t;
    if (!std::regex_match(msg_type, t, type_with_suffix)) refuse(origin, line_number, raw, "unreadable type");
    const std::string base = idl_base_type(t[1].str());
    if (base.empty()) refuse(origin, line_number, raw, "type outside the mapping");
    if (!t[2].matched) {
      member.type = base;
    } else if (t[3].length() == 0) {
      member.type = "sequence<" + base + ">";
    } else {
      member.type = base;
      member.array_length = std::stoul(t[3].str());
      if (member.array_length == 0) refuse(origin, line_number, raw, "array of length 0");
    }
    definition.members.push_back(member);
  }
  return definition;
}

// ---- IDL -----------------------------------------------------------------------------------------

// "unsigned  long" -> "unsigned long", "sequence< T >" -> "sequence<T>": one spelling to compare.
std::string normalize_idl_type(const std::string& type) {
  std::string spaced = std::regex_replace(trim(type), std::regex(R"(\s+)"), " ");
  return std::regex_replace(spaced, std::regex(R"(\s*(<|>|::)\s*)"), "$1");
}

bool is_idl_member_type(const std::string& type) {
  // Fully qualified only: fastddsgen -typeros2 and rosidl both write them that way, and resolving
  // relative names would need a real IDL scope lookup.
  static const std::regex qualified(R"([a-z][a-z0-9_]*::msg::[A-Z][A-Za-z0-9]*)");
  static const std::regex sequence(R"(sequence<(.+)>)");
  std::smatch m;
  if (std::regex_match(type, m, sequence)) {
    const std::string element = m[1].str();
    return is_idl_primitive(element) || std::regex_match(element, qualified);
  }
  return is_idl_primitive(type) || std::regex_match(type, qualified);
}

// Reads the one message `message` that a glassfuse_msgs_<message>.idl declares, laid out as rosidl
// lays it out: module <package> { module msg { [module <message>_Constants { const ...; };]
// struct <message> { ...; }; }; }; with #include lines at the top. Included files are not followed.
MessageDefinition parse_idl(const std::string& text, const std::string& origin, const std::string& message) {
  static const std::regex include(R"(#include\s+"[^"]+")");
  static const std::regex module_open(R"(module\s+([A-Za-z_]\w*)\s*\{)");
  static const std::regex struct_open(R"(struct\s+([A-Za-z_]\w*)\s*(\{)?)");
  static const std::regex constant(R"(const\s+(.+?)\s+([A-Z][A-Z0-9_]*)\s*=\s*(-?[0-9]+)\s*;)");
  static const std::regex member(R"((.+?)\s+([a-z][a-z0-9_]*)\s*(\[\s*([0-9]+)\s*\])?\s*;)");

  enum class Block { Module, Constants, Struct };
  std::vector<Block> open;  // innermost last
  bool awaiting_struct_brace = false;
  bool struct_seen = false;
  MessageDefinition definition;

  int line_number = 0;
  for (const auto& raw : lines_of(text)) {
    ++line_number;
    if (raw.find("/*") != std::string::npos) refuse(origin, line_number, raw, "block comments are not read");
    const std::string line = trim(raw.substr(0, raw.find("//")));
    if (line.empty()) continue;

    if (awaiting_struct_brace) {
      if (line != "{") refuse(origin, line_number, raw, "expected '{' after the struct");
      awaiting_struct_brace = false;
      open.push_back(Block::Struct);
      continue;
    }
    std::smatch m;
    if (std::regex_match(line, include)) {
      if (!open.empty()) refuse(origin, line_number, raw, "#include inside a module");
      continue;
    }
    if (line == "};") {
      if (open.empty()) refuse(origin, line_number, raw, "closes nothing");
      open.pop_back();
      continue;
    }
    if (std::regex_match(line, m, module_open)) {
      const std::string name = m[1].str();
      const bool expected = (open.empty() && name == kPackage) ||
                            (open.size() == 1 && name == "msg") ||
                            (open.size() == 2 && name == message + "_Constants");
      if (!expected) refuse(origin, line_number, raw, "module outside the layout " + std::string(kPackage) + "::msg");
      open.push_back(open.size() == 2 ? Block::Constants : Block::Module);
      continue;
    }
    if (std::regex_match(line, m, struct_open)) {
      if (open.size() != 2 || m[1].str() != message || struct_seen)
        refuse(origin, line_number, raw, "expected the one struct " + message + " in " + kPackage + "::msg");
      struct_seen = true;
      if (m[2].matched) open.push_back(Block::Struct);
      else awaiting_struct_brace = true;
      continue;
    }
    if (!open.empty() && open.back() == Block::Constants && std::regex_match(line, m, constant)) {
      const std::string type = normalize_idl_type(m[1].str());
      if (!is_idl_integer(type)) refuse(origin, line_number, raw, "constant of a type that is not an integer");
      definition.constants.push_back({type, m[2].str(), std::stoll(m[3].str())});
      continue;
    }
    if (!open.empty() && open.back() == Block::Struct && std::regex_match(line, m, member)) {
      Member parsed;
      parsed.type = normalize_idl_type(m[1].str());
      parsed.name = m[2].str();
      if (!is_idl_member_type(parsed.type)) refuse(origin, line_number, raw, "type outside the mapping");
      if (m[3].matched) {
        parsed.array_length = std::stoul(m[4].str());
        if (parsed.array_length == 0) refuse(origin, line_number, raw, "array of length 0");
      }
      definition.members.push_back(parsed);
      continue;
    }
    refuse(origin, line_number, raw, "cannot read");
  }
  if (awaiting_struct_brace || !open.empty()) throw std::runtime_error(origin + ": ends inside a block");
  if (!struct_seen) throw std::runtime_error(origin + ": declares no struct " + message);
  return definition;
}

// ---- comparison ----------------------------------------------------------------------------------

std::string idl_line(const Member& member) {
  std::string line = member.type + " " + member.name;
  if (member.array_length != 0) line += "[" + std::to_string(member.array_length) + "]";
  return line;
}

std::string idl_line(const Constant& constant) {
  return "const " + constant.type + " " + constant.name + " = " + std::to_string(constant.value);
}

template <typename Entry>
void compare_in_order(const char* what, const std::vector<Entry>& from_msg, const std::vector<Entry>& from_idl,
                      std::vector<std::string>& differences) {
  const std::size_t count = std::max(from_msg.size(), from_idl.size());
  for (std::size_t i = 0; i < count; ++i) {
    const std::string prefix = std::string(what) + " " + std::to_string(i + 1) + ": ";
    if (i >= from_idl.size()) {
      differences.push_back(prefix + "only in the .msg: " + idl_line(from_msg[i]));
    } else if (i >= from_msg.size()) {
      differences.push_back(prefix + "only in the IDL: " + idl_line(from_idl[i]));
    } else if (idl_line(from_msg[i]) != idl_line(from_idl[i])) {
      differences.push_back(prefix + "the .msg says '" + idl_line(from_msg[i]) + "', the IDL '" +
                            idl_line(from_idl[i]) + "'");
    }
  }
}

// Every way the two definitions disagree; empty when they say the same thing.
std::vector<std::string> differences_between(const MessageDefinition& from_msg, const MessageDefinition& from_idl) {
  std::vector<std::string> differences;
  compare_in_order("constant", from_msg.constants, from_idl.constants, differences);
  compare_in_order("field", from_msg.members, from_idl.members, differences);
  return differences;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += "\n  " + line;
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// ---- the shipped package against the compiled IDL ------------------------------------------------

class ShippedMessage : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedMessage, MsgSaysWhatTheCompiledIdlSays) {
  const std::string message = GetParam();
  const std::string msg_path = std::string(GLASSFUSE_SOURCE_DIR) + "/ros2/glassfuse_msgs/msg/" + message + ".msg";
  const std::string idl_path = std::string(GLASSFUSE_SOURCE_DIR) + "/idl/ros2/glassfuse_msgs_" + message + ".idl";

  const MessageDefinition from_msg = parse_msg(read_text(msg_path), msg_path);
  const MessageDefinition from_idl = parse_idl(read_text(idl_path), idl_path, message);

  // An empty parse would agree with an empty parse; both files declare fields.
  ASSERT_FALSE(from_msg.members.empty()) << msg_path;
  const auto differences = differences_between(from_msg, from_idl);
  EXPECT_TRUE(differences.empty()) << msg_path << " and " << idl_path << " disagree:" << joined(differences);
}

INSTANTIATE_TEST_SUITE_P(GlassfuseMsgs, ShippedMessage, ::testing::Values("GlassDetection", "GlassDetections"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

// ---- the checker itself, on in-memory text -------------------------------------------------------

// Every mapping entry once, as the .msg and as fastddsgen -typeros2 writes it.
constexpr char kSampleMsg[] = R"(# a comment line
uint8 MODE_A=0
int32 OFFSET=-3        # trailing comment
float32 f
float64 d
uint8 u8
byte b
int32 i32
uint32 u32
int64 i64
uint64 u64
bool flag
string label
float32[3] triple
float64[] values
std_msgs/Header header
sensor_msgs/RegionOfInterest roi
Sample[] children
)";

constexpr char kSampleIdl[] = R"(#include "sensor_msgs_CameraInfo.idl"  // Header, RegionOfInterest

module glassfuse_msgs {
module msg {

module Sample_Constants {
    const octet MODE_A = 0;
    const long OFFSET = -3;
};

struct Sample
{
    float f;
    double d;
    octet u8;
    octet b;
    long i32;
    unsigned long u32;
    long long i64;
    unsigned long long u64;
    boolean flag;
    string label;
    float triple[3];
    sequence<double> values;
    std_msgs::msg::Header header;
    sensor_msgs::msg::RegionOfInterest roi;
    sequence<glassfuse_msgs::msg::Sample> children;
};

}; // module msg
}; // module glassfuse_msgs
)";

std::vector<std::string> sample_differences(const std::string& msg_text, const std::string& idl_text) {
  return differences_between(parse_msg(msg_text, "Sample.msg"), parse_idl(idl_text, "Sample.idl", "Sample"));
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("'" + from + "' not in the sample");
  return text.replace(at, from.size(), to);
}

// The baseline for the failures below: without it, "reports a difference" could mean "always does".
TEST(MsgIdlChecker, AgreesOnEveryMappedTypeWrittenBothWays) {
  const auto differences = sample_differences(kSampleMsg, kSampleIdl);
  EXPECT_TRUE(differences.empty()) << joined(differences);
}

TEST(MsgIdlChecker, ReportsARenamedField) {
  const auto differences = sample_differences(replaced(kSampleMsg, "float64 d\n", "float64 distance\n"), kSampleIdl);
  ASSERT_EQ(differences.size(), 1u) << joined(differences);
  EXPECT_EQ(differences[0], "field 2: the .msg says 'double distance', the IDL 'double d'");
}

TEST(MsgIdlChecker, ReportsAFieldOnOneSideOnly) {
  const auto differences = sample_differences(std::string(kSampleMsg) + "uint32 extra\n", kSampleIdl);
  ASSERT_EQ(differences.size(), 1u) << joined(differences);
  EXPECT_EQ(differences[0], "field 16: only in the .msg: unsigned long extra");
}

TEST(MsgIdlChecker, ReportsATypeAnArrayLengthAndAConstantThatDiffer) {
  std::string msg = replaced(kSampleMsg, "uint32 u32", "int32 u32");
  msg = replaced(msg, "float32[3] triple", "float32[4] triple");
  msg = replaced(msg, "MODE_A=0", "MODE_A=1");
  const auto differences = sample_differences(msg, kSampleIdl);
  EXPECT_EQ(differences, (std::vector<std::string>{
                             "constant 1: the .msg says 'const octet MODE_A = 1', the IDL 'const octet MODE_A = 0'",
                             "field 6: the .msg says 'long u32', the IDL 'unsigned long u32'",
                             "field 11: the .msg says 'float triple[4]', the IDL 'float triple[3]'",
                         }))
      << joined(differences);
}

// A line neither parser can read fails with that line, rather than being skipped and the rest agreeing.
void expect_refused(const std::string& msg_text, const std::string& idl_text, const std::string& line) {
  try {
    sample_differences(msg_text, idl_text);
    ADD_FAILURE() << "read; expected the line '" << line << "' refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'" + line + "'"), std::string::npos) << e.what();
  }
}

TEST(MsgIdlChecker, RefusesLinesItCannotRead) {
  expect_refused(replaced(kSampleMsg, "float32 f\n", "float32 f 1.5\n"), kSampleIdl, "float32 f 1.5");  // default
  expect_refused(replaced(kSampleMsg, "string label\n", "string<=8 label\n"), kSampleIdl, "string<=8 label");
  expect_refused(std::string(kSampleMsg) + "int16 unmapped\n", kSampleIdl, "int16 unmapped");
  expect_refused(kSampleMsg, replaced(kSampleIdl, "    float f;\n", "    @key float f;\n"), "    @key float f;");
  expect_refused(kSampleMsg, replaced(kSampleIdl, "    double d;\n", "    double d\n"), "    double d");
  expect_refused(kSampleMsg, replaced(kSampleIdl, "    octet b;\n", "    sequence<octet, 8> b;\n"),
                 "    sequence<octet, 8> b;");
}

}  // namespace
}  // namespace glassfuse::ros
