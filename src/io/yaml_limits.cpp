#include "glassfuse/io/yaml_limits.hpp"

#include <fcntl.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace glassfuse::io {

namespace {

[[noreturn]] void refuse(const YAML::Mark& mark, const std::string& message) {
  throw YAML::ParserException(mark, message);
}

// Walks the parser's events (which never expand aliases) and refuses what the limits forbid,
// before yaml-cpp builds a node tree.
class LimitChecker : public YAML::EventHandler {
 public:
  explicit LimitChecker(const YamlLimits& limits) : limits_(limits) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) refuse(mark, "more than one YAML document");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, "~"); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    refuse(mark, "aliases (*name) are not accepted in glassfuse files");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& text) override {
    value(mark, text);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Level {
    bool is_map = false;
    bool expecting_key = true;
    std::set<std::string> keys;
  };

  void count(const YAML::Mark& mark) {
    if (++nodes_ > limits_.max_nodes) refuse(mark, "more than " + std::to_string(limits_.max_nodes) + " YAML nodes");
  }
  // A scalar: a map key (checked for duplicates) or a value.
  void value(const YAML::Mark& mark, const std::string& text) {
    count(mark);
    if (stack_.empty() || !stack_.back().is_map) return;
    Level& map = stack_.back();
    if (map.expecting_key) {
      if (!map.keys.insert(text).second) refuse(mark, "duplicate key '" + text + "'");
    }
    map.expecting_key = !map.expecting_key;
  }
  void open(const YAML::Mark& mark, bool is_map) {
    count(mark);
    if (!stack_.empty() && stack_.back().is_map) {
      Level& parent = stack_.back();
      if (parent.expecting_key) refuse(mark, "a map or sequence as a map key is not accepted");
      parent.expecting_key = true;
    }
    if (stack_.size() >= limits_.max_depth) refuse(mark, "nested deeper than " + std::to_string(limits_.max_depth));
    Level level;
    level.is_map = is_map;
    stack_.push_back(std::move(level));
  }
  void close() {
    if (!stack_.empty()) stack_.pop_back();
  }

  const YamlLimits& limits_;
  std::vector<Level> stack_;
  size_t nodes_ = 0;
  int documents_ = 0;
};

}  // namespace

std::string read_regular_file(const std::string& path, size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error(path + ": not a regular file");
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    ::close(fd);
    throw std::runtime_error(path + ": " + std::to_string(st.st_size) + " bytes, more than the " +
                             std::to_string(max_bytes) + " accepted");
  }
  std::string bytes(static_cast<size_t>(st.st_size), '\0');
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the file shrank while read: keep what is there
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  bytes.resize(done);
  return bytes;
}

YAML::Node load_yaml_text(const std::string& text, const YamlLimits& limits) {
  if (text.size() > limits.max_bytes) {
    refuse(YAML::Mark(), std::to_string(text.size()) + " bytes, more than the " + std::to_string(limits.max_bytes) +
                             " accepted");
  }
  {
    std::istringstream in(text);
    YAML::Parser parser(in);
    LimitChecker checker(limits);
    while (parser.HandleNextDocument(checker)) {
    }
  }
  return YAML::Load(text);
}

YAML::Node load_yaml_file(const std::string& path, const YamlLimits& limits) {
  std::string text;
  try {
    text = read_regular_file(path, limits.max_bytes);
  } catch (const std::runtime_error& e) {
    YAML::Mark start;
    start.line = 0;
    refuse(start, e.what());
  }
  return load_yaml_text(text, limits);
}

}  // namespace glassfuse::io
