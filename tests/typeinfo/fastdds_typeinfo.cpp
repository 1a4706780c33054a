// Discovers the 7 wire types of a running pursuit from the wire with Fast DDS 2.9's dynamic types, linking no
// generated code: each topic's writer from on_publisher_discovery (its type name, and the type object or the
// XTypes type information its discovery data carries), the types it depends on from the writer's type lookup
// service (get_types, answered in on_type_discovery), a DynamicType built from them
// (TypeObjectFactory::build_dynamic_type; register_remote_type for type information), then a reader of that
// topic whose DynamicData samples are printed member by member. Prints what it found (discovery_report.hpp);
// exit 1 naming what was not found within --timeout. Listener callbacks (Fast DDS threads) only store under
// the mutex; the main thread does the rest.
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include <fastdds/dds/builtin/typelookup/TypeLookupManager.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "discovery_report.hpp"
#include "fastdds_type_builder.hpp"

namespace {

namespace f = eprosima::fastdds::dds;
namespace t = eprosima::fastrtps::types;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using typeinfo::fastdds::find;
using typeinfo::fastdds::Known;
using typeinfo::fastdds::missingDependencies;
using typeinfo::fastdds::structOf;

const char* const kProgram = "fastdds_typeinfo";

// What discovery said of one topic's writer.
struct Seen {
  std::string type_name;
  std::string type_source;    // "type object", "type information" or empty
  t::TypeIdentifier type_id;  // with a complete type object, when the discovery data carries one
  t::TypeObject type_object;
  t::TypeInformation type_information;  // when it carries XTypes 1.3 type information instead
  bool reliable = false, transient_local = false;
};

// Discovery as the listener hears it (Fast DDS threads: they only store, under `mutex`).
struct Discovered final : f::DomainParticipantListener {
  std::mutex mutex;
  std::map<std::string, Seen> writers;                               // by topic, the first writer seen
  std::vector<std::pair<t::TypeIdentifier, t::TypeObject>> replies;  // type lookup answers, not yet used
  std::map<std::string, t::DynamicType_ptr> remote;                  // register_remote_type's, by type name

  void on_publisher_discovery(f::DomainParticipant*, WriterDiscoveryInfo&& info) override {
    if (info.status != WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    const std::string topic = info.info.topicName().to_string();
    bool ours = false;
    for (auto name : typeinfo::kTopics) ours = ours || name == topic;
    std::lock_guard<std::mutex> lock(mutex);
    if (!ours || writers.count(topic) != 0) return;
    Seen& seen = writers[topic];
    seen.type_name = info.info.typeName().to_string();
    seen.reliable = info.info.m_qos.m_reliability.kind == f::RELIABLE_RELIABILITY_QOS;
    seen.transient_local = info.info.m_qos.m_durability.kind != f::VOLATILE_DURABILITY_QOS;
    if (info.info.has_type() && info.info.type().m_type_object._d() == t::EK_COMPLETE) {
      seen.type_object = info.info.type().m_type_object;
      seen.type_id = info.info.type_id().m_type_identifier;
      seen.type_source = "type object";
    } else if (info.info.has_type_id() && info.info.type_id().m_type_identifier._d() == t::EK_COMPLETE) {
      seen.type_id = info.info.type_id().m_type_identifier;  // the type object is the type lookup's to give
      seen.type_source = "type identifier";
    } else if (info.info.has_type_information() && info.info.type_information().assigned()) {
      seen.type_information = info.info.type_information().type_information;
      seen.type_source = "type information";
    }
  }
  // A reply to get_types (a valid request id); what discovery itself carries comes in on_publisher_discovery.
  void on_type_discovery(f::DomainParticipant*, const eprosima::fastrtps::rtps::SampleIdentity& request,
                         const eprosima::fastrtps::string_255&, const t::TypeIdentifier* id,
                         const t::TypeObject* object, t::DynamicType_ptr) override {
    if (request == f::builtin::INVALID_SAMPLE_IDENTITY || id == nullptr || object == nullptr) return;
    std::lock_guard<std::mutex> lock(mutex);
    replies.emplace_back(*id, *object);
  }
};

// One topic as the main thread resolves and reads it.
struct Topic {
  typeinfo::TopicReport report;
  Seen seen;
  t::DynamicType_ptr type;
  bool object_asked = false;  // get_types for its type object
  bool deps_asked = false;    // get_types for the types it depends on, or register_remote_type
  f::DataReader* reader = nullptr;
  int samples = 0;
};

// The topic's DynamicType: built from its type object (in the discovery data, or asked of the writer's type
// lookup service by type identifier) once every type it depends on is known (asked likewise), or asked with
// register_remote_type for XTypes 1.3 type information. Main thread; each request is sent once.
void resolveType(f::DomainParticipant* participant, Discovered& discovered, const Known& known,
                 Topic& topic) {
  const std::string& source = topic.seen.type_source;
  if (source == "type object" || source == "type identifier") {
    const t::TypeObject* object =
        source == "type object" ? &topic.seen.type_object : find(known, topic.seen.type_id);
    if (object == nullptr) {
      if (!topic.object_asked) participant->get_types(t::TypeIdentifierSeq{topic.seen.type_id});
      topic.object_asked = true;
      topic.report.missing = "its type object was asked with get_types, no answer";
      return;
    }
    const t::TypeIdentifierSeq missing = missingDependencies(*object, known);
    if (missing.empty()) {
      topic.type = structOf(topic.seen.type_name, *object, known);
      if (!topic.type)
        topic.report.missing = "its type object has a member of a kind this program does not build";
    } else {
      if (!topic.deps_asked) participant->get_types(missing);
      topic.deps_asked = true;
      topic.report.missing =
          std::to_string(missing.size()) + " type(s) it depends on asked with get_types, no answer";
    }
  } else if (source == "type information" && !topic.deps_asked) {
    topic.deps_asked = true;
    std::function<void(const std::string&, const t::DynamicType_ptr)> done =
        [&discovered](const std::string& name, const t::DynamicType_ptr type) {
          std::lock_guard<std::mutex> lock(discovered.mutex);
          discovered.remote[name] = type;
        };
    const auto rc =
        participant->register_remote_type(topic.seen.type_information, topic.seen.type_name, done);
    topic.report.missing = rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK
                               ? "register_remote_type sent its type lookup requests, no type came back"
                               : "register_remote_type refused the type information";
  } else if (source.empty()) {
    topic.report.missing = "its discovery data carries no type object, type identifier or type information";
  }
}

}  // namespace

namespace {

// The members of a struct type in declaration order (MemberId order).
std::vector<t::DynamicTypeMember*> membersOf(const t::DynamicType_ptr& type) {
  std::map<t::MemberId, t::DynamicTypeMember*> members;
  type->get_all_members(members);
  std::vector<t::DynamicTypeMember*> ordered;
  for (auto& [id, member] : members) ordered.push_back(member);
  return ordered;
}

// One member's value as discovery_report.hpp prints it: a scalar, a "string", a sequence as [its size].
std::string valueOf(t::DynamicData& data, const t::DynamicTypeMember& member) {
  const t::MemberId id = member.get_id();
  char text[64];
  switch (member.get_descriptor()->get_kind()) {
    case t::TK_BOOLEAN:
      return data.get_bool_value(id) ? "1" : "0";
    case t::TK_BYTE:
      return std::to_string(data.get_byte_value(id));
    case t::TK_CHAR8:
      return std::to_string(static_cast<int>(data.get_char8_value(id)));
    case t::TK_INT16:
      return std::to_string(data.get_int16_value(id));
    case t::TK_UINT16:
      return std::to_string(data.get_uint16_value(id));
    case t::TK_INT32:
      return std::to_string(data.get_int32_value(id));
    case t::TK_UINT32:
      return std::to_string(data.get_uint32_value(id));
    case t::TK_INT64:
      return std::to_string(data.get_int64_value(id));
    case t::TK_UINT64:
      return std::to_string(data.get_uint64_value(id));
    case t::TK_FLOAT32:
      std::snprintf(text, sizeof text, "%g", data.get_float32_value(id));
      return text;
    case t::TK_FLOAT64:
      std::snprintf(text, sizeof text, "%g", data.get_float64_value(id));
      return text;
    case t::TK_STRING8:
      return "\"" + data.get_string_value(id) + "\"";
    case t::TK_SEQUENCE:
    case t::TK_ARRAY: {
      t::DynamicData* items = data.loan_value(id);
      if (items == nullptr) return "?";
      const std::string count = "[" + std::to_string(items->get_item_count()) + "]";
      data.return_loaned_value(items);
      return count;
    }
    default:
      return "?";
  }
}

// A reader of the topic with its DynamicType, with the writer's reliability and durability. Our own type
// support announces neither type object nor type information: matching is by type name, as with Cyclone.
bool createReader(f::DomainParticipant* participant, f::Subscriber* subscriber, Topic& topic) {
  f::TypeSupport support(new t::DynamicPubSubType(topic.type));
  support->auto_fill_type_object(false);
  support->auto_fill_type_information(false);
  if (support.register_type(participant, topic.seen.type_name) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    topic.report.missing = "register_type refused the DynamicType";
    return false;
  }
  f::Topic* dds_topic =
      participant->create_topic(topic.report.topic, topic.seen.type_name, f::TOPIC_QOS_DEFAULT);
  if (dds_topic == nullptr) {
    topic.report.missing = "create_topic refused";
    return false;
  }
  f::DataReaderQos qos = subscriber->get_default_datareader_qos();
  qos.reliability().kind = topic.seen.reliable ? f::RELIABLE_RELIABILITY_QOS : f::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      topic.seen.transient_local ? f::TRANSIENT_LOCAL_DURABILITY_QOS : f::VOLATILE_DURABILITY_QOS;
  topic.reader = subscriber->create_datareader(dds_topic, qos);
  if (topic.reader == nullptr) topic.report.missing = "create_datareader refused";
  return topic.reader != nullptr;
}

// The reader's pending samples into the report: the first, and a later one for --second.
void takeSamples(Topic& topic, const std::string& second) {
  t::DynamicData* data = t::DynamicDataFactory::get_instance()->create_data(topic.type);
  f::SampleInfo info;
  while (topic.reader->take_next_sample(data, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || (topic.samples > 0 && topic.report.topic != second)) continue;
    std::string sample;
    for (t::DynamicTypeMember* member : membersOf(topic.type))
      sample += (sample.empty() ? "" : " ") + member->get_name() + "=" + valueOf(*data, *member);
    if (topic.samples++ == 0) {
      topic.report.sample = sample;
    } else if (topic.report.second.empty() && sample != topic.report.sample) {
      topic.report.second = sample;
    }
  }
  t::DynamicDataFactory::get_instance()->delete_data(data);
}

// Under the listener's lock: what discovery brought since the last pass, into the main thread's topics.
void collect(Discovered& discovered, Known& known, std::vector<Topic>& topics) {
  std::lock_guard<std::mutex> lock(discovered.mutex);
  for (auto& [id, object] : discovered.replies)
    if (object._d() == t::EK_COMPLETE && object.complete()._d() == t::TK_STRUCTURE &&
        find(known, id) == nullptr)
      known.emplace_back(id, object);
  discovered.replies.clear();
  for (Topic& topic : topics) {
    auto w = discovered.writers.find(topic.report.topic);
    if (topic.report.type_name.empty() && w != discovered.writers.end()) {
      topic.seen = w->second;
      topic.report.type_name = topic.seen.type_name;
      topic.report.type_source = topic.seen.type_source;
    }
    auto r = discovered.remote.find(topic.report.type_name);
    if (!topic.type && r != discovered.remote.end()) topic.type = r->second;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const typeinfo::Options options = typeinfo::parseOptions(argc, argv, kProgram);
  auto* factory = f::DomainParticipantFactory::get_instance();
  factory->load_profiles();  // FASTRTPS_DEFAULT_PROFILES_FILE's default profile, if any
  f::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(kProgram);
  qos.wire_protocol().builtin.typelookup_config.use_client = true;  // get_types, register_remote_type
  Discovered discovered;
  f::DomainParticipant* participant = factory->create_participant(options.domain, qos, &discovered);
  if (participant == nullptr) {
    std::fprintf(stderr, "%s: no participant on domain %d\n", kProgram, options.domain);
    return 1;
  }
  f::Subscriber* subscriber = participant->create_subscriber(f::SUBSCRIBER_QOS_DEFAULT);
  std::vector<Topic> topics;
  for (auto name : typeinfo::kTopics) {
    topics.emplace_back();
    topics.back().report.topic = name;
  }
  Known known;  // the complete struct type objects the type lookup service answered with
  const auto deadline = std::chrono::steady_clock::now() + options.timeout;
  auto done = [&] {
    for (const Topic& topic : topics)
      if (!typeinfo::complete(topic.report, options)) return false;
    return true;
  };
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    collect(discovered, known, topics);
    for (Topic& topic : topics) {
      if (!topic.report.type_name.empty() && !topic.type) resolveType(participant, discovered, known, topic);
      if (topic.type && topic.report.members.empty()) {
        for (t::DynamicTypeMember* member : membersOf(topic.type))
          topic.report.members.push_back(member->get_name());
        topic.report.missing.clear();
      }
      if (topic.type && topic.reader == nullptr) createReader(participant, subscriber, topic);
      if (topic.reader != nullptr) takeSamples(topic, options.second);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::vector<typeinfo::TopicReport> reports;
  for (const Topic& topic : topics) reports.push_back(topic.report);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return typeinfo::finish(reports, options, kProgram);
}
