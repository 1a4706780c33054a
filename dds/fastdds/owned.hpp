// Internal to the Fast DDS backend: owners of its entities (each deleted by the entity that created it,
// children before parents by the owners' order of destruction) and the one translation of Fast DDS's
// return codes and null entities into Status. Destructors log a refused delete and never throw. Owner's
// thread only.
#pragma once

#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <memory>
#include <string>

#include "pursuit/core/result.hpp"

namespace pursuit::dds::fastdds {

namespace f = eprosima::fastdds::dds;

// Success when Fast DDS returned OK, else `refused` (what was refused; Fast DDS prints its own detail).
inline Status check(ReturnCode_t rc, std::string refused) {
  if (rc == ReturnCode_t::RETCODE_OK) return {};
  return Error{std::move(refused)};
}

inline const char* nameOf(const f::Publisher*) { return "publisher"; }
inline const char* nameOf(const f::Subscriber*) { return "subscriber"; }
inline const char* nameOf(const f::Topic*) { return "topic"; }
inline const char* nameOf(const f::DataWriter*) { return "writer"; }
inline const char* nameOf(const f::DataReader*) { return "reader"; }

// Deletes an entity through its parent's delete_*(); logs when Fast DDS refuses.
template <typename Parent, typename T, ReturnCode_t (Parent::*kDelete)(const T*)>
struct Deleter {
  Parent* parent = nullptr;
  void operator()(T* entity) const noexcept {
    if ((parent->*kDelete)(entity) != ReturnCode_t::RETCODE_OK)
      spdlog::warn("fastdds: could not delete a {}", nameOf(entity));
  }
};
struct ParticipantDeleter {
  void operator()(f::DomainParticipant* p) const noexcept {
    if (f::DomainParticipantFactory::get_instance()->delete_participant(p) != ReturnCode_t::RETCODE_OK)
      spdlog::warn("fastdds: could not delete the participant");
  }
};

using ParticipantPtr = std::unique_ptr<f::DomainParticipant, ParticipantDeleter>;
template <typename Parent, typename T, ReturnCode_t (Parent::*kDelete)(const T*)>
using Owned = std::unique_ptr<T, Deleter<Parent, T, kDelete>>;
using PublisherPtr = Owned<f::DomainParticipant, f::Publisher, &f::DomainParticipant::delete_publisher>;
using SubscriberPtr = Owned<f::DomainParticipant, f::Subscriber, &f::DomainParticipant::delete_subscriber>;
using TopicPtr = Owned<f::DomainParticipant, f::Topic, &f::DomainParticipant::delete_topic>;
using WriterPtr = Owned<f::Publisher, f::DataWriter, &f::Publisher::delete_datawriter>;
using ReaderPtr = Owned<f::Subscriber, f::DataReader, &f::Subscriber::delete_datareader>;

// Owns what `parent` created, or `refused` when Fast DDS returned no entity.
template <typename Owner, typename T, typename Parent>
Result<Owner> own(T* entity, Parent* parent, std::string refused) {
  if (!entity) return Error{std::move(refused)};
  return Owner(entity, typename Owner::deleter_type{parent});
}
inline Result<ParticipantPtr> own(f::DomainParticipant* participant, std::string refused) {
  if (!participant) return Error{std::move(refused)};
  return ParticipantPtr(participant);
}

}  // namespace pursuit::dds::fastdds
