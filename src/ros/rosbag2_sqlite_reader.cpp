// rosbag2's sqlite3 storage: a `topics` table (id, name, type, serialization_format) and a
// `messages` table (topic_id, timestamp, data), read in timestamp order as `ros2 bag play` does.
#include <sqlite3.h>

#include "glassfuse/io/echoed.hpp"
#include "glassfuse/ros/bag_reader.hpp"

namespace glassfuse::ros {

namespace {

using io::echoed;

class Rosbag2SqliteReader : public BagReader {
 public:
  explicit Rosbag2SqliteReader(const std::string& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw BagError(path + ": cannot open as sqlite3 (" + why + ")");
    }
    try {
      load_topics();
      total_ = count_messages();
      prepare(messages_, "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
    } catch (...) {
      sqlite3_finalize(messages_);
      sqlite3_close(db_);
      throw;
    }
  }
  ~Rosbag2SqliteReader() override {
    sqlite3_finalize(messages_);
    sqlite3_close(db_);
  }

  std::string path() const override { return path_; }
  std::string format() const override { return "rosbag2 sqlite3"; }
  const std::vector<TopicInfo>& topics() override { return topics_; }

  bool next(BagMessage& message) override {
    const int rc = sqlite3_step(messages_);
    if (rc == SQLITE_DONE) return false;
    if (rc != SQLITE_ROW) fail("reading message row " + std::to_string(read_ + 1));
    const int64_t topic_id = sqlite3_column_int64(messages_, 0);
    size_t topic = topics_.size();
    for (size_t i = 0; i < topic_ids_.size(); ++i) {
      if (topic_ids_[i] == topic_id) topic = i;
    }
    if (topic == topics_.size()) {
      throw BagError(path_ + ": message row " + std::to_string(read_ + 1) + " names topic id " + std::to_string(topic_id) +
                     ", which the topics table does not have");
    }
    message.topic = &topics_[topic];
    message.log_time_ns = sqlite3_column_int64(messages_, 1);
    const auto* blob = static_cast<const uint8_t*>(sqlite3_column_blob(messages_, 2));
    message.data.assign(blob, blob + sqlite3_column_bytes(messages_, 2));
    ++read_;
    return true;
  }

  double progress() const override { return total_ == 0 ? 1.0 : static_cast<double>(read_) / static_cast<double>(total_); }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw BagError(path_ + ": sqlite3 error " + what + ": " + sqlite3_errmsg(db_) + " (a damaged or truncated .db3?)");
  }
  void prepare(sqlite3_stmt*& statement, const char* sql) {
    if (sqlite3_prepare_v2(db_, sql, -1, &statement, nullptr) != SQLITE_OK) fail(std::string("preparing '") + sql + "'");
  }
  void load_topics() {
    sqlite3_stmt* s = nullptr;
    prepare(s, "SELECT id, name, type, serialization_format FROM topics ORDER BY id");
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      const auto text = [s](int column) {
        const auto* p = sqlite3_column_text(s, column);
        return std::string(p ? reinterpret_cast<const char*>(p) : "");
      };
      const std::string format = text(3);
      if (format != "cdr") {
        // Both texts are read before the statement is finalised: finalising frees them.
        const std::string message = path_ + ": topic '" + echoed(text(1)) + "' is serialized as '" + echoed(format) +
                                    "', only cdr is understood";
        sqlite3_finalize(s);
        throw BagError(message);
      }
      topic_ids_.push_back(sqlite3_column_int64(s, 0));
      topics_.push_back({text(1), ros2_type_name(text(2)), Serialization::cdr, 0});
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) fail("reading the topics table");
    prepare(s, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      for (size_t i = 0; i < topic_ids_.size(); ++i) {
        if (topic_ids_[i] == sqlite3_column_int64(s, 0)) topics_[i].message_count = static_cast<uint64_t>(sqlite3_column_int64(s, 1));
      }
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) fail("counting messages");
  }
  uint64_t count_messages() const {
    uint64_t n = 0;
    for (const auto& t : topics_) n += t.message_count;
    return n;
  }

  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* messages_ = nullptr;
  std::vector<TopicInfo> topics_;
  std::vector<int64_t> topic_ids_;
  uint64_t total_ = 0, read_ = 0;
};

}  // namespace

std::unique_ptr<BagReader> open_rosbag2_sqlite(const std::string& path) {
  return std::make_unique<Rosbag2SqliteReader>(path);
}

}  // namespace glassfuse::ros
