#pragma once
// Cyclone DDS C API ownership and error helpers shared by the test-only Cyclone tools
// (cyclone-ros2-check, cyclone-secure-check). Test-only: no glassfuse code.
#include <dds/dds.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cyclone_check {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline dds_entity_t checked(dds_entity_t entity, const std::string& what) {
  if (entity < 0) throw DdsError(what + ": " + dds_strretcode(entity));
  return entity;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DdsError("cannot read the Cyclone DDS configuration '" + path + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Deletes a Cyclone entity and all it contains (a domain: everything) however run() ends.
struct Owned {
  explicit Owned(dds_entity_t e) : entity(e) {}
  ~Owned() {
    if (entity > 0) dds_delete(entity);
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  dds_entity_t entity;
};

// Owns the QoS object dds_create_qos returns.
struct Qos {
  Qos() : q(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(q); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* q;
};

}  // namespace cyclone_check
