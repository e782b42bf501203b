#pragma once
// Files that are either whole or absent, whatever moment the process dies at (kill -9, a crash):
// written under a temporary name in the same folder, then renamed over the final name (rename(2) is
// atomic). And an append-only CSV whose every row goes out in one write(2), so a row is never torn.
// This covers the process dying; a power cut can still lose what the kernel had not yet written.
#include <opencv2/core.hpp>
#include <string>

namespace glassfuse::io {

// Throws std::runtime_error naming the file.
void write_file_atomically(const std::string& path, const void* data, size_t size);
void write_file_atomically(const std::string& path, const std::string& bytes);
void write_png_atomically(const std::string& path, const cv::Mat& image);

// The temporary sibling name used for `path` (hidden, so listings and globs of *.png skip it).
std::string temporary_name(const std::string& path);

class AppendOnlyFile {
 public:
  // Opens an existing file for appending (O_APPEND); throws if it cannot.
  explicit AppendOnlyFile(const std::string& path);
  ~AppendOnlyFile();
  AppendOnlyFile(const AppendOnlyFile&) = delete;
  AppendOnlyFile& operator=(const AppendOnlyFile&) = delete;
  // One write(2) of the whole line (a '\n' is added): on disk as a whole once this returns.
  void append_line(const std::string& line);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace glassfuse::io
