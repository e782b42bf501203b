#include "glassfuse/ros/transform_messages.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include "byte_cursor.hpp"
#include "glassfuse/ros/messages.hpp"

namespace glassfuse::ros {

namespace {

// Reads the fields both encodings share, in order; CDR aligns them, ROS 1 packs them.
class FieldReader {
 public:
  virtual ~FieldReader() = default;
  virtual int64_t stamp() = 0;  // builtin_interfaces/Time (ROS 1: time, after the header's seq)
  virtual std::string string() = 0;
  virtual double number() = 0;
  virtual uint32_t count() = 0;
  virtual void header_seq() {}  // ROS 1's std_msgs/Header starts with a seq

  void header(FrameTransform& t) {
    header_seq();
    t.stamp_ns = stamp();
    t.parent = string();
  }
  void pose(FrameTransform& t) {
    const double x = number(), y = number(), z = number();
    t.translation = {x, y, z};
    const double qx = number(), qy = number(), qz = number(), qw = number();
    t.rotation = Eigen::Quaterniond(qw, qx, qy, qz);
  }
};

class CdrFields : public FieldReader {
 public:
  explicit CdrFields(const std::vector<uint8_t>& data)
      : buffer_(reinterpret_cast<char*>(const_cast<uint8_t*>(data.data())), data.size()),
        cdr_(buffer_, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR) {
    cdr_.read_encapsulation();
  }
  int64_t stamp() override {
    int32_t sec = 0;
    uint32_t nanosec = 0;
    cdr_.deserialize(sec);
    cdr_.deserialize(nanosec);
    return static_cast<int64_t>(sec) * 1000000000LL + nanosec;
  }
  std::string string() override {
    std::string s;
    cdr_.deserialize(s);
    return s;
  }
  double number() override {
    double v = 0;
    cdr_.deserialize(v);
    return v;
  }
  uint32_t count() override {
    uint32_t n = 0;
    cdr_.deserialize(n);
    return n;
  }

 private:
  eprosima::fastcdr::FastBuffer buffer_;
  eprosima::fastcdr::Cdr cdr_;
};

class Ros1Fields : public FieldReader {
 public:
  explicit Ros1Fields(const std::vector<uint8_t>& data) : c_(data.data(), data.size()) {}
  void header_seq() override { c_.read<uint32_t>(); }
  int64_t stamp() override {
    const uint32_t sec = c_.read<uint32_t>();
    const uint32_t nsec = c_.read<uint32_t>();
    return static_cast<int64_t>(sec) * 1000000000LL + nsec;
  }
  std::string string() override { return c_.string_with_u32_length(); }
  double number() override { return c_.read<double>(); }
  uint32_t count() override { return c_.read<uint32_t>(); }

 private:
  ByteCursor c_;
};

// The smallest TransformStamped: a header and child of empty strings (ROS 1: 4 + 8 + 4 + 4 bytes)
// and 7 doubles; a count claiming more than the bytes left could hold is refused before any loop.
constexpr size_t kMinTransformBytes = 20 + 7 * 8;

template <class F>
auto decode_with(const std::vector<uint8_t>& data, Serialization serialization, const char* type, F&& read) {
  try {
    if (serialization == Serialization::cdr) {
      CdrFields r(data);
      return read(static_cast<FieldReader&>(r));
    }
    Ros1Fields r(data);
    return read(static_cast<FieldReader&>(r));
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw MessageError(std::string(type) + ": CDR of " + std::to_string(data.size()) + " bytes does not decode (" + e.what() + ")");
  } catch (const ShortRead& e) {
    throw MessageError(std::string(type) + ": ROS 1 message of " + std::to_string(data.size()) + " bytes is cut short (" + e.what() + ")");
  }
}

}  // namespace

std::vector<FrameTransform> decode_tf_message(const std::vector<uint8_t>& data, Serialization serialization) {
  return decode_with(data, serialization, "TFMessage", [&](FieldReader& r) {
    const uint32_t n = r.count();
    if (n > data.size() / kMinTransformBytes) {
      throw MessageError("TFMessage claims " + std::to_string(n) + " transforms in " + std::to_string(data.size()) + " bytes");
    }
    std::vector<FrameTransform> out(n);
    for (FrameTransform& t : out) {
      r.header(t);
      t.child = r.string();
      r.pose(t);
    }
    return out;
  });
}

FrameTransform decode_odometry(const std::vector<uint8_t>& data, Serialization serialization) {
  return decode_with(data, serialization, "Odometry", [&](FieldReader& r) {
    FrameTransform t;
    r.header(t);
    t.child = r.string();
    r.pose(t);  // pose.pose; the covariance and the twist after it are not needed
    return t;
  });
}

}  // namespace glassfuse::ros
