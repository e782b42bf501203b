// libFuzzer, SQL-level: the input is an SQL script run on an empty database file, which the
// rosbag2 reader then opens and reads whole. Mutating SQL text reaches what byte flips of a .db3
// rarely do (a topic's serialization_format other than cdr, a message naming no topic, NULL and
// oversized columns, a table of the wrong shape). The seeds (corpus/rosbag2_sqlite/) are rosbag2's
// own schema with a few topics and messages; the crash of issue 27 (a non-cdr topic) is one edit
// away from them. ATTACH and long-running statements are refused, so the script stays in its file.
#include <sqlite3.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "glassfuse/ros/bag_reader.hpp"

namespace fs = std::filesystem;

namespace {

// No other database file, no extension: the script may only build this one.
int authorize(void*, int action, const char*, const char*, const char*, const char*) {
  return action == SQLITE_ATTACH || action == SQLITE_DETACH ? SQLITE_DENY : SQLITE_OK;
}

// Stops a statement after ~1 M virtual machine steps (a recursive CTE could run for ever).
int progress(void* steps) { return ++*static_cast<int*>(steps) > 1000 ? 1 : 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      (fs::temp_directory_path() / ("glassfuse_fuzz_rosbag2_" + std::to_string(::getpid()) + ".db3")).string();
  if (size > 64 * 1024) return 0;
  fs::remove(path);
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) {
    sqlite3_close(db);
    return 0;
  }
  // No fsync per statement (each INSERT is a transaction): 300 ms an input became ~2 ms.
  sqlite3_exec(db, "PRAGMA synchronous=OFF; PRAGMA journal_mode=MEMORY", nullptr, nullptr, nullptr);
  sqlite3_set_authorizer(db, authorize, nullptr);
  int steps = 0;
  sqlite3_progress_handler(db, 1000, progress, &steps);
  sqlite3_limit(db, SQLITE_LIMIT_LENGTH, 1 << 20);  // no blob or string above 1 MiB
  const std::string script(reinterpret_cast<const char*>(data), size);
  sqlite3_exec(db, script.c_str(), nullptr, nullptr, nullptr);  // whatever part of it runs
  sqlite3_close(db);
  try {
    auto bag = glassfuse::ros::open_bag(path);
    bag->topics();
    glassfuse::ros::BagMessage m;
    for (int i = 0; i < 10000 && bag->next(m); ++i) {
    }
  } catch (const glassfuse::ros::BagError&) {
    // a refusal naming the file is the expected outcome for a bad database
  }
  return 0;
}
