#include "glassfuse/ros/messages.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include "byte_cursor.hpp"

namespace glassfuse::ros {

namespace {

template <class T>
void decode_cdr(const std::vector<uint8_t>& data, T& out) {
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<uint8_t*>(data.data())), data.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    out.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw MessageError("CDR of " + std::to_string(data.size()) + " bytes does not decode (" + e.what() + ")");
  }
}

template <class T>
std::vector<uint8_t> encode(const T& message) {
  std::vector<uint8_t> bytes(T::getCdrSerializedSize(message) + 4);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(bytes.data()), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  message.serialize(cdr);
  bytes.resize(cdr.getSerializedDataLength());
  return bytes;
}

// ROS 1 serialization: fields in order, little-endian, packed; strings and arrays u32-length-prefixed.
class Ros1Reader {
 public:
  explicit Ros1Reader(const std::vector<uint8_t>& data) : c_(data.data(), data.size()) {}
  void header(std_msgs::msg::Header& h) {
    c_.read<uint32_t>();  // seq: ROS 2 has none
    h.stamp().sec(static_cast<int32_t>(c_.read<uint32_t>()));
    h.stamp().nanosec(c_.read<uint32_t>());
    h.frame_id(c_.string_with_u32_length());
  }
  template <class T>
  T value() { return c_.read<T>(); }
  std::string string() { return c_.string_with_u32_length(); }
  std::vector<uint8_t> bytes() {
    const uint32_t n = c_.read<uint32_t>();
    const uint8_t* p = c_.take(n, "byte array");
    return std::vector<uint8_t>(p, p + n);
  }
  template <size_t N>
  void doubles(std::array<double, N>& out) {
    for (auto& v : out) v = c_.read<double>();
  }
  std::vector<double> double_sequence() {
    const uint32_t n = c_.read<uint32_t>();
    if (n > c_.remaining() / 8) throw ShortRead("double array of " + std::to_string(n) + " runs past the message");
    std::vector<double> out(n);
    for (auto& v : out) v = c_.read<double>();
    return out;
  }

 private:
  ByteCursor c_;
};

template <class T, class F>
void decode_any(const std::vector<uint8_t>& data, Serialization serialization, T& out, F&& ros1) {
  if (serialization == Serialization::cdr) return decode_cdr(data, out);
  try {
    Ros1Reader r(data);
    ros1(r, out);
  } catch (const ShortRead& e) {
    throw MessageError("ROS 1 message of " + std::to_string(data.size()) + " bytes is cut short (" + e.what() + ")");
  }
}

}  // namespace

void decode(const std::vector<uint8_t>& data, Serialization serialization, sensor_msgs::msg::Image& out) {
  decode_any(data, serialization, out, [](Ros1Reader& r, sensor_msgs::msg::Image& m) {
    r.header(m.header());
    m.height(r.value<uint32_t>());
    m.width(r.value<uint32_t>());
    m.encoding(r.string());
    m.is_bigendian(r.value<uint8_t>());
    m.step(r.value<uint32_t>());
    m.data(r.bytes());
  });
}

void decode(const std::vector<uint8_t>& data, Serialization serialization, sensor_msgs::msg::CompressedImage& out) {
  decode_any(data, serialization, out, [](Ros1Reader& r, sensor_msgs::msg::CompressedImage& m) {
    r.header(m.header());
    m.format(r.string());
    m.data(r.bytes());
  });
}

void decode(const std::vector<uint8_t>& data, Serialization serialization, sensor_msgs::msg::CameraInfo& out) {
  decode_any(data, serialization, out, [](Ros1Reader& r, sensor_msgs::msg::CameraInfo& m) {
    r.header(m.header());
    m.height(r.value<uint32_t>());
    m.width(r.value<uint32_t>());
    m.distortion_model(r.string());
    m.d(r.double_sequence());
    r.doubles(m.k());
    r.doubles(m.r());
    r.doubles(m.p());
    m.binning_x(r.value<uint32_t>());
    m.binning_y(r.value<uint32_t>());
    m.roi().x_offset(r.value<uint32_t>());
    m.roi().y_offset(r.value<uint32_t>());
    m.roi().height(r.value<uint32_t>());
    m.roi().width(r.value<uint32_t>());
    m.roi().do_rectify(r.value<uint8_t>() != 0);
  });
}

void decode(const std::vector<uint8_t>& data, Serialization serialization, sensor_msgs::msg::Range& out) {
  decode_any(data, serialization, out, [](Ros1Reader& r, sensor_msgs::msg::Range& m) {
    r.header(m.header());
    m.radiation_type(r.value<uint8_t>());
    m.field_of_view(r.value<float>());
    m.min_range(r.value<float>());
    m.max_range(r.value<float>());
    m.range(r.value<float>());
  });
}

void decode(const std::vector<uint8_t>& data, Serialization serialization, geometry_msgs::msg::PoseStamped& out) {
  decode_any(data, serialization, out, [](Ros1Reader& r, geometry_msgs::msg::PoseStamped& m) {
    r.header(m.header());
    auto& p = m.pose().position();
    p.x(r.value<double>());
    p.y(r.value<double>());
    p.z(r.value<double>());
    auto& q = m.pose().orientation();
    q.x(r.value<double>());
    q.y(r.value<double>());
    q.z(r.value<double>());
    q.w(r.value<double>());
  });
}

std::vector<uint8_t> encode_cdr(const sensor_msgs::msg::Image& message) { return encode(message); }
std::vector<uint8_t> encode_cdr(const sensor_msgs::msg::CameraInfo& message) { return encode(message); }
std::vector<uint8_t> encode_cdr(const sensor_msgs::msg::Range& message) { return encode(message); }
std::vector<uint8_t> encode_cdr(const geometry_msgs::msg::PoseStamped& message) { return encode(message); }

int64_t to_nanoseconds(const builtin_interfaces::msg::Time& stamp) {
  return static_cast<int64_t>(stamp.sec()) * 1000000000LL + static_cast<int64_t>(stamp.nanosec());
}

builtin_interfaces::msg::Time to_time(int64_t stamp_ns) {
  builtin_interfaces::msg::Time t;
  int64_t sec = stamp_ns / 1000000000LL, nsec = stamp_ns % 1000000000LL;
  if (nsec < 0) {
    nsec += 1000000000LL;
    --sec;
  }
  t.sec(static_cast<int32_t>(sec));
  t.nanosec(static_cast<uint32_t>(nsec));
  return t;
}

}  // namespace glassfuse::ros
