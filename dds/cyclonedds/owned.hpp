// Internal to the Cyclone DDS backend: owners of what its C API creates (an entity, a QoS, a listener)
// and the one translation of its return codes into Status. Destructors log a refused delete and never
// throw. Owner's thread only.
#pragma once

#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <utility>

#include "pursuit/core/result.hpp"

namespace pursuit::dds::cyclonedds {

// `before` + Cyclone's name of `rc` + `after`: what Cyclone refused and why.
inline Error refused(const std::string& before, dds_return_t rc, const std::string& after = "") {
  return Error{before + dds_strretcode(rc) + after};
}
// Success when `rc` is not an error, else refused(before, rc, after).
inline Status check(dds_return_t rc, const std::string& before, const std::string& after = "") {
  if (rc >= 0) return {};
  return refused(before, rc, after);
}

// An entity (domain, participant, topic, reader, writer), deleted with its children when its owner goes.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() { reset(); }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      e_ = std::exchange(o.e_, 0);
    }
    return *this;
  }
  dds_entity_t get() const { return e_; }
  explicit operator bool() const { return e_ > 0; }
  void reset() noexcept {
    if (e_ > 0)
      if (const dds_return_t rc = dds_delete(e_); rc < 0)
        spdlog::warn("cyclonedds: could not delete entity {}: {}", e_, dds_strretcode(rc));
    e_ = 0;
  }

 private:
  dds_entity_t e_ = 0;
};

// Owns `e`, or refused(before, e, after) when `e` is Cyclone's error code.
inline Result<Entity> own(dds_entity_t e, const std::string& before, const std::string& after = "") {
  if (e < 0) return refused(before, e, after);
  return Entity(e);
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;
struct ListenerDeleter {
  void operator()(dds_listener_t* l) const noexcept { dds_delete_listener(l); }
};
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

}  // namespace pursuit::dds::cyclonedds
