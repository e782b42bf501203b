#pragma once
// Little-endian reads from a byte range with bounds checks: every record and message parser reads
// through this, so a short or corrupt buffer is an error with a position, never an overread.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace glassfuse::ros {

class ShortRead : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteCursor {
 public:
  ByteCursor(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t position() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  bool done() const { return pos_ >= size_; }
  const uint8_t* here() const { return data_ + pos_; }

  template <class T>
  T read() {
    need(sizeof(T), "value");
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));  // the host is little-endian (x86-64, arm64)
    pos_ += sizeof(T);
    return v;
  }
  const uint8_t* take(size_t n, const char* what) {
    need(n, what);
    const uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  void skip(size_t n) { take(n, "bytes"); }
  std::string string_with_u32_length() {
    const uint32_t n = read<uint32_t>();
    const uint8_t* p = take(n, "string");
    return std::string(reinterpret_cast<const char*>(p), n);
  }

 private:
  void need(size_t n, const char* what) const {
    if (n > size_ - pos_) {
      throw ShortRead(std::string("need ") + std::to_string(n) + " bytes of " + what + " at offset " +
                      std::to_string(pos_) + ", only " + std::to_string(size_ - pos_) + " left");
    }
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace glassfuse::ros
