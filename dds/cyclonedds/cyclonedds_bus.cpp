// The Cyclone DDS 0.10 backend of the bus (C API): one participant, a writer and (when subscribed) a reader
// per topic of DESIGN §7. Listener callbacks run on Cyclone threads and only convert and enqueue.
#include <dds/dds.h>
#include <dds/version.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>

#include "../src/dds_backend.hpp"
#include "convert.hpp"
#include "owned.hpp"
#include "pursuit/dds/qos.hpp"

namespace pursuit::dds {
using namespace protocol;  // NOLINT(google-build-using-namespace): the messages this backend carries
namespace {

template <typename C>
struct Descriptor;
template <>
struct Descriptor<pursuit_GridMap> {
  static const dds_topic_descriptor_t* get() { return &pursuit_GridMap_desc; }
};
template <>
struct Descriptor<pursuit_WorldState> {
  static const dds_topic_descriptor_t* get() { return &pursuit_WorldState_desc; }
};
template <>
struct Descriptor<pursuit_MoveIntent> {
  static const dds_topic_descriptor_t* get() { return &pursuit_MoveIntent_desc; }
};
template <>
struct Descriptor<pursuit_SkillAdvert> {
  static const dds_topic_descriptor_t* get() { return &pursuit_SkillAdvert_desc; }
};
template <>
struct Descriptor<pursuit_RoleProposal> {
  static const dds_topic_descriptor_t* get() { return &pursuit_RoleProposal_desc; }
};
template <>
struct Descriptor<pursuit_RoleCommit> {
  static const dds_topic_descriptor_t* get() { return &pursuit_RoleCommit_desc; }
};
template <>
struct Descriptor<pursuit_AgentStatus> {
  static const dds_topic_descriptor_t* get() { return &pursuit_AgentStatus_desc; }
};

using cyclonedds::Entity;
using cyclonedds::QosPtr;

// qosOf(t) (qos.hpp) for a writer or a reader.
QosPtr qosFor(Topic t, bool reader) {
  QosPtr q(dds_create_qos());
  const TopicQos topic = qosOf(t);
  dds_qset_reliability(q.get(), topic.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(q.get(),
                      topic.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, reader ? topic.reader_depth : topic.writer_depth);
  if (reader) dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);  // own messages are not delivered
  return q;
}

// The project's defaults, then CYCLONEDDS_URI, then the profile, then the command's network options
// (network.hpp), so that each later source wins: reliable writers heartbeat every kHeartbeatPeriod (qos.hpp)
// while data is
// unacknowledged, as the Fast DDS backend's do (Cyclone's default of 100 ms doubles the repair time of a
// lost sample; at 10 % loss a lockstep tick waits on one most of the time), a reader asks for what it
// misses 10 ms after a heartbeat (default 100 ms) and asks again after 200 ms when the repair itself was
// lost (default 3 s, longer than the world's 2 s intent deadline: at 30 % loss a tick then timed out and
// the run left the `sim` trajectory); unicast peers without multicast
// and with participant indices for kParticipantsPerAddress processes behind one address; the interface.
std::string configFor(const NetworkConfig& net) {
  std::string xml;
  if (!net.interface_name.empty())
    xml +=
        "<General><Interfaces><NetworkInterface name=\"" + net.interface_name + "\"/></Interfaces></General>";
  if (!net.peer_addresses.empty()) {
    xml +=
        "<General><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</"
        "ParticipantIndex>"
        "<MaxAutoParticipantIndex>" +
        std::to_string(kParticipantsPerAddress - 1) + "</MaxAutoParticipantIndex><Peers>";
    for (const std::string& peer : net.peer_addresses) xml += "<Peer address=\"" + peer + "\"/>";
    xml += "</Peers></Discovery>";
  }
  auto domain = [](const std::string& body) {
    return "<CycloneDDS><Domain id=\"any\">" + body + "</Domain></CycloneDDS>";
  };
  std::string sources = domain("<Internal><HeartbeatInterval>" + std::to_string(kHeartbeatPeriod.count()) +
                               "ms</HeartbeatInterval><NackDelay>10ms</NackDelay>"
                               "<AutoReschedNackDelay>200ms</AutoReschedNackDelay></Internal>");
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri && *uri) sources += std::string(",") + uri;
  if (!net.profile.empty()) sources += ",file://" + net.profile;
  if (!xml.empty()) {
    sources += ',';  // (two appends: `"," + std::string&&` trips a false -Wrestrict of g++ 12)
    sources += domain(xml);
  }
  return sources;
}

#ifndef PURSUIT_CYCLONE_SECURITY_DIR
#define PURSUIT_CYCLONE_SECURITY_DIR ""  // the plugins on the library path
#endif

// DDS Security (security.hpp) as Cyclone names it: the same dds.sec.* file properties as `file:` URIs, plus
// where each builtin plugin is and its entry points (dds/CMakeLists.txt finds the folder).
void applySecurity(const SecurityFiles& files, dds_qos_t* qos) {
  if (!files.enabled()) return;
  const auto file = [](const std::string& path) { return "file:" + path; };
  const std::string dir = PURSUIT_CYCLONE_SECURITY_DIR;
  const auto plugin = [&](const char* kind, const char* library, const char* entry) {
    const std::string prefix = std::string("dds.sec.") + kind + ".library.";
    const std::string path = dir.empty() ? std::string(library) : dir + "lib" + library + ".so";
    dds_qset_prop(qos, (prefix + "path").c_str(), path.c_str());
    dds_qset_prop(qos, (prefix + "init").c_str(), (std::string("init_") + entry).c_str());
    dds_qset_prop(qos, (prefix + "finalize").c_str(), (std::string("finalize_") + entry).c_str());
  };
  plugin("auth", "dds_security_auth", "authentication");
  plugin("access", "dds_security_ac", "access_control");
  plugin("crypto", "dds_security_crypto", "crypto");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file(files.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file(files.certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file(files.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file(files.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file(files.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file(files.permissions).c_str());
}

class CycloneDdsBus final : public detail::DdsBackend {
 public:
  CycloneDdsBus() : DdsBackend("cyclonedds") {
    for (auto& c : contexts_) c.inbox = &inbox_;
  }

  Status open(const DdsOptions& options) override {
    check_writes_ = options.check_writes;
    const std::string config = configFor(options.network);
    const std::string domain = std::to_string(options.domain);
    auto created =
        cyclonedds::own(dds_create_domain(static_cast<dds_domainid_t>(options.domain), config.c_str()),
                        "Cyclone DDS refused the configuration of domain " + domain + " (",
                        "; its errors are printed above): " + config);
    if (!created) return created.error();
    domain_ = std::move(created).value();
    QosPtr pq(dds_create_qos());
    dds_qset_entity_name(pq.get(), options.name.empty() ? "pursuit" : options.name.c_str());
    applySecurity(options.security, pq.get());
    created = cyclonedds::own(
        dds_create_participant(static_cast<dds_domainid_t>(options.domain), pq.get(), nullptr),
        "Cyclone DDS refused to create a participant on domain " + domain + ": ",
        options.security.enabled() ? " (with --secure: its security errors are printed above)" : "");
    if (!created) return created.error();
    participant_ = std::move(created).value();
    Status added = add<pursuit_GridMap>(Topic::kMap, options);
    if (added) added = add<pursuit_WorldState>(Topic::kState, options);
    if (added) added = add<pursuit_MoveIntent>(Topic::kIntent, options);
    if (added) added = add<pursuit_SkillAdvert>(Topic::kAdvert, options);
    if (added) added = add<pursuit_RoleProposal>(Topic::kProposal, options);
    if (added) added = add<pursuit_RoleCommit>(Topic::kCommit, options);
    if (added) added = add<pursuit_AgentStatus>(Topic::kStatus, options);
    return added;
  }

  void flush(std::chrono::milliseconds timeout) override {
    const auto deadline = Clock::now() + timeout;  // one deadline for every writer, not one each
    for (const Entity& w : writers_)
      if (w) {
        const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
        dds_wait_for_acks(w.get(), std::max<dds_duration_t>(left.count(), 0));
      }
  }

  std::size_t matchedReaders(Topic topic) const override {
    const Entity& w = writers_[static_cast<std::size_t>(topic)];
    dds_publication_matched_status_t status{};
    if (!w || dds_get_publication_matched_status(w.get(), &status) != DDS_RETCODE_OK) return 0;
    return status.current_count;
  }

 private:
  bool writes(Topic t) const override { return static_cast<bool>(writers_[static_cast<std::size_t>(t)]); }

  Status write(const Message& message) override {
    const auto t = static_cast<std::size_t>(topicOf(message));
    dds_return_t rc = DDS_RETCODE_OK;
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, GridMapMsg>)
            rc = write<cyclonedds::GridMapWire>(t, m);
          else if constexpr (std::is_same_v<M, WorldStateMsg>)
            rc = write<cyclonedds::WorldStateWire>(t, m);
          else if constexpr (std::is_same_v<M, MoveIntentMsg>)
            rc = write<cyclonedds::MoveIntentWire>(t, m);
          else if constexpr (std::is_same_v<M, SkillAdvertMsg>)
            rc = write<cyclonedds::SkillAdvertWire>(t, m);
          else if constexpr (std::is_same_v<M, RoleProposalMsg>)
            rc = write<cyclonedds::RoleProposalWire>(t, m);
          else if constexpr (std::is_same_v<M, RoleCommitMsg>)
            rc = write<cyclonedds::RoleCommitWire>(t, m);
          else
            rc = write<cyclonedds::AgentStatusWire>(t, m);
        },
        message);
    const std::string topic(topicName(topicOf(message)));
    Status written = cyclonedds::check(rc, "cyclonedds: write on " + topic + " failed: ");
    if (!written) spdlog::warn("{}", written.error().message);
    return written;
  }

  template <typename Wire, typename M>
  dds_return_t write(std::size_t t, const M& m) {
    Wire wire;
    cyclonedds::toWire(m, wire);
    return dds_write(writers_[t].get(), &wire.sample);
  }
  // What a reader's listener needs: the inbox, and the participant of each writer it has read from (the
  // sample info names a writer by a local instance handle; its GUID takes a look-up, done once a writer).
  struct ReaderContext {
    detail::Inbox* inbox = nullptr;
    std::mutex mutex;  // guards senders (one listener call at a time per reader, but not promised)
    std::map<dds_instance_handle_t, Sender> senders;

    Sender senderOf(dds_entity_t reader, dds_instance_handle_t writer) {
      std::lock_guard lock(mutex);
      if (auto it = senders.find(writer); it != senders.end()) return it->second;
      Sender sender;  // unknown (all zero) when the writer is already gone
      if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer)) {
        std::copy(ep->participant_key.v, ep->participant_key.v + sender.prefix.size(), sender.prefix.begin());
        dds_builtintopic_free_endpoint(ep);
        senders[writer] = sender;
      }
      return sender;
    }
  };

  template <typename C>
  static void onData(dds_entity_t reader, void* arg) {  // a Cyclone thread: convert and enqueue only
    auto* context = static_cast<ReaderContext*>(arg);
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    std::vector<Delivery> batch;  // one lock and one wake-up of the agent's loop per take
    for (;;) {
      const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i)
        if (infos[i].valid_data)
          batch.push_back({cyclonedds::fromWire(*static_cast<const C*>(samples[i])),
                           context->senderOf(reader, infos[i].publication_handle)});
      dds_return_loan(reader, samples, n);
      context->inbox->pushAll(batch);
    }
  }

  template <typename C>
  Status add(Topic t, const DdsOptions& options) {
    // Not even the topic when this endpoint neither reads nor writes it: under DDS Security a topic outside
    // the permissions is refused.
    if (!options.writes.has(t) && !options.topics.has(t)) return {};
    const auto i = static_cast<std::size_t>(t);
    const std::string name(topicName(t));
    auto topic = cyclonedds::own(
        dds_create_topic(participant_.get(), Descriptor<C>::get(), name.c_str(), nullptr, nullptr),
        "Cyclone DDS refused to create topic " + name + ": ");
    if (!topic) return topic.error();
    topics_[i] = std::move(topic).value();
    if (options.writes.has(t)) {
      auto writer = cyclonedds::own(
          dds_create_writer(participant_.get(), topics_[i].get(), qosFor(t, false).get(), nullptr),
          "Cyclone DDS refused to create a writer on " + name + ": ",
          options.security.enabled() ? " (the permissions do not let this identity publish it)" : "");
      if (!writer) return writer.error();
      writers_[i] = std::move(writer).value();
    }
    if (options.topics.has(t)) {
      cyclonedds::ListenerPtr listener(dds_create_listener(&contexts_[i]));
      dds_lset_data_available(listener.get(), &CycloneDdsBus::onData<C>);
      auto reader = cyclonedds::own(
          dds_create_reader(participant_.get(), topics_[i].get(), qosFor(t, true).get(), listener.get()),
          "Cyclone DDS refused to create a reader on " + name + ": ",
          options.security.enabled() ? " (the permissions do not let this identity subscribe to it)" : "");
      if (!reader) return reader.error();
      readers_[i] = std::move(reader).value();
    }
    return {};
  }

  // Made with the bus, before Cyclone starts its threads (in open()): what the listeners read of them
  // happens before, through the threads' creation, and not through Cyclone's own (uninstrumented) atomics.
  // They outlive the readers (declared first, destroyed last).
  std::array<ReaderContext, kTopicCount> contexts_;
  // Destroyed bottom up: readers, writers, topics, the participant, the domain.
  Entity domain_;
  Entity participant_;
  std::array<Entity, kTopicCount> topics_;
  std::array<Entity, kTopicCount> writers_;
  std::array<Entity, kTopicCount> readers_;
};

}  // namespace

std::string ddsVendor() { return std::string("cyclonedds ") + DDS_VERSION; }

std::unique_ptr<detail::DdsBackend> detail::newDdsBackend() { return std::make_unique<CycloneDdsBus>(); }

}  // namespace pursuit::dds
