// The Fast DDS 2.9 backend of the bus: one DomainParticipant, a writer and (when subscribed) a reader per
// topic of DESIGN §7. Listener callbacks run on Fast DDS threads and only convert and enqueue.
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/config.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>

#include "../src/dds_backend.hpp"
#include "checked_type.hpp"
#include "convert.hpp"
#include "owned.hpp"
#if PURSUIT_FASTDDS_TID_CACHE
#include "tid_cache.hpp"
#endif
#include "pursuit/dds/qos.hpp"

// fastddsgen -typeobject's registration of every type of idl/pursuit.idl with Fast DDS's TypeObjectFactory
// (pursuitTypeObject.cxx). Declared here, not included: its header brings fastrtps/types at file scope,
// which C++20 code of ours cannot include (cmake/PursuitIdl.cmake).
void registerpursuitTypes();

namespace pursuit::dds {
using namespace protocol;  // NOLINT(google-build-using-namespace): the messages this backend carries
namespace {

namespace f = eprosima::fastdds::dds;

// A std::chrono duration as Fast DDS's (seconds and nanoseconds); negative ones as zero.
eprosima::fastrtps::Duration_t durationOf(std::chrono::nanoseconds d) {
  const auto ns = std::max<std::int64_t>(d.count(), 0);
  return {static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

// qosOf(t) (qos.hpp) on top of the profile's default data_writer and data_reader.
void applyQos(Topic t, f::DataWriterQos& w, f::DataReaderQos& r) {
  const TopicQos q = qosOf(t);
  w.reliability().kind = q.reliable ? f::RELIABLE_RELIABILITY_QOS : f::BEST_EFFORT_RELIABILITY_QOS;
  r.reliability().kind = w.reliability().kind;
  w.durability().kind = q.transient_local ? f::TRANSIENT_LOCAL_DURABILITY_QOS : f::VOLATILE_DURABILITY_QOS;
  r.durability().kind = w.durability().kind;
  w.history().kind = r.history().kind = f::KEEP_LAST_HISTORY_QOS;
  w.history().depth = q.writer_depth;
  r.history().depth = q.reader_depth;
  // Unless a profile set another period (config/fastdds/localhost.xml does: many processes on one host).
  auto& period = w.reliable_writer_qos().times.heartbeatPeriod;
  if (period == f::DATAWRITER_QOS_DEFAULT.reliable_writer_qos().times.heartbeatPeriod)
    period = durationOf(kHeartbeatPeriod);
  // No heartbeat piggybacked on every sample: each one makes every reader schedule an acknowledgement, a
  // wake-up of its event thread; the periodic heartbeat above acknowledges in batches.
  w.reliable_writer_qos().disable_heartbeat_piggyback = true;
  // One instance per agent (4096 at most on the wire); Fast DDS's default of 10 instances would silently
  // drop every agent past the tenth.
  for (auto* limits : {&w.resource_limits(), &r.resource_limits()}) {
    limits->max_instances = 4096;
    limits->max_samples_per_instance = limits == &r.resource_limits() ? r.history().depth : w.history().depth;
    limits->max_samples = 4096 * kReaderDepth;
    limits->allocated_samples = 16;
  }
  // Samples are allocated as they come, not preallocated to the (large) IDL bounds.
  w.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  r.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

// The command's network options on top of the profile (network.hpp): unicast peers with a participant
// range large enough for kParticipantsPerAddress processes behind one address, the interface, and a
// discovery server (a CLIENT of server id 0).
Status applyNetwork(const NetworkConfig& net, f::DomainParticipantQos& qos) {
  namespace rtps = eprosima::fastrtps::rtps;
  auto& builtin = qos.wire_protocol().builtin;
  auto locator = [](const std::string& address, std::uint32_t port) {
    rtps::Locator_t l;
    l.kind = LOCATOR_KIND_UDPv4;
    rtps::IPLocator::setIPv4(l, address);
    l.port = port;
    return l;
  };
  for (const std::string& peer : net.peer_addresses) builtin.initialPeersList.push_back(locator(peer, 0));
  if (!net.server_address.empty()) {
    rtps::RemoteServerAttributes server;
    if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix))
      return Error{"Fast DDS has no default GUID prefix for discovery server 0"};
    server.metatrafficUnicastLocatorList.push_back(locator(net.server_address, net.server_port));
    builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
    builtin.discovery_config.m_DiscoveryServers.push_back(server);
  }
  if (net.peer_addresses.empty() && net.interface_name.empty()) return {};
  // The UDP transports get the participant range and the interface; with the built-in transports, they
  // become an explicit UDPv4 transport plus shared memory (what the built-ins are).
  auto& transport = qos.transport();
  if (transport.use_builtin_transports) {
    transport.use_builtin_transports = false;
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  }
  bool udp = false;
  for (auto& t : transport.user_transports)
    if (auto* u = dynamic_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(t.get())) {
      udp = true;
      if (!net.peer_addresses.empty())
        u->maxInitialPeersRange = std::max<std::uint32_t>(u->maxInitialPeersRange, kParticipantsPerAddress);
      if (!net.interface_address.empty()) u->interfaceWhiteList = {net.interface_address};
    }
  if (!udp) return Error{"the Fast DDS profile has no UDPv4 transport, which --peers and --interface need"};
  return {};
}

// XTypes for tools that do not link our generated code (docs/inspect.md): the type objects of every wire
// type, registered once per process before the first endpoint (announceTypeIdentifier reads them), and the
// participant's type lookup service, which gives them to whoever asks by type identifier.
void serveTypes(f::DomainParticipantQos& qos) {
  static std::once_flag registered;
  std::call_once(registered, [] { registerpursuitTypes(); });
  qos.wire_protocol().builtin.typelookup_config.use_server = true;
}

// What the endpoints of `type` announce of it: its complete type identifier (PID_TYPE_IDV1), by which a tool
// asks the type lookup service for the type objects. Neither the type object itself (PID_TYPE_OBJECTV1): a
// Fast DDS 2.9 participant that does not know AgentPose crashes building WorldState's from it; nor XTypes 1.3
// type information (PID_TYPE_INFORMATION): Cyclone DDS 0.10.2 cannot parse Fast DDS 2.9's and drops the
// endpoint (docs/decisions.md, "Type information on the wire").
void announceTypeIdentifier(f::TopicDataType& type) {
  type.auto_fill_type_object(false);
  type.auto_fill_type_information(false);
  const auto* id =
      eprosima::fastrtps::types::TypeObjectFactory::get_instance()->get_type_identifier(type.getName(), true);
  if (id == nullptr) return;  // not one of idl/pursuit.idl's types: announced by name only
  eprosima::fastdds::dds::TypeIdV1 announced;
  announced.m_type_identifier = *id;
  type.type_identifier(announced);
}

// DDS Security (security.hpp) as Fast DDS names it: the builtin PKI-DH authentication, Access-Permissions
// access control and AES-GCM-GMAC cryptography, each file a `file://` URI (the form Fast DDS 2.9 parses).
void applySecurity(const SecurityFiles& files, f::DomainParticipantQos& qos) {
  if (!files.enabled()) return;
  auto& p = qos.properties().properties();
  const auto file = [](const std::string& path) { return "file://" + path; };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(files.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(files.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(files.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(files.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(files.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(files.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // UDP only: with Fast DDS 2.9's shared-memory transport, one to three pairs of pursuers of a secure
  // 13-process run never heard each other within 30-60 s (11 of 13 tries, on a loaded 2-core host); over
  // UDP alone every try started within 10 s (docs/security.md).
  auto& transport = qos.transport();
  if (transport.use_builtin_transports) {
    transport.use_builtin_transports = false;
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  auto& user = transport.user_transports;
  user.erase(std::remove_if(user.begin(), user.end(),
                            [](const auto& t) {
                              return dynamic_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
                                         t.get()) != nullptr;
                            }),
             user.end());
}

template <typename Wire>
class Listener final : public f::DataReaderListener {
 public:
  Listener(detail::Inbox& inbox, const eprosima::fastrtps::rtps::GuidPrefix_t& self)
      : inbox_(inbox), self_(self) {}
  void on_data_available(f::DataReader* reader) override {  // a Fast DDS thread: convert and enqueue only
    Wire sample;
    f::SampleInfo info;
    std::vector<Delivery> batch;  // one lock and one wake-up of the agent's loop for all that is pending
    // Fast DDS 2.9 cannot keep a participant's own samples from its readers (ignore_participant is not
    // implemented and the ignore_local_endpoints property came in a later release), so they are taken
    // and dropped here by the writer's GUID prefix; Cyclone's readers ignore them (IGNORELOCAL).
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      const auto& writer = info.sample_identity.writer_guid().guidPrefix;
      if (!info.valid_data || writer == self_) continue;
      Delivery d{Message(fastdds::fromWire(sample)), {}};
      std::copy(std::begin(writer.value), std::end(writer.value), d.sender.prefix.begin());
      batch.push_back(std::move(d));
    }
    inbox_.pushAll(batch);
  }

 private:
  detail::Inbox& inbox_;
  eprosima::fastrtps::rtps::GuidPrefix_t self_;
};

class FastDdsBus final : public detail::DdsBackend {
 public:
  FastDdsBus() : DdsBackend("fastdds") {}

  Status open(const DdsOptions& options) override {
    check_writes_ = options.check_writes;
#if PURSUIT_FASTDDS_TID_CACHE
    fastdds::installTidCache();
#endif
    // The factory's default QoS: the default profile of FASTRTPS_DEFAULT_PROFILES_FILE when one is given.
    // The factory reads that file only in load_profiles() (or create_participant); asking for the default
    // QoS before would return the built-in one and silently drop the profile.
    auto* factory = f::DomainParticipantFactory::get_instance();
    // (load_profiles() reports OK in 2.9.1 even when FASTRTPS_DEFAULT_PROFILES_FILE is broken; Fast DDS
    // prints its XML errors itself.)
    factory->load_profiles();
    // --dds-profile: its default participant profile (is_default_profile="true") becomes the factory's;
    // unlike load_profiles(), load_XML_profiles_file() fails on a malformed file.
    const NetworkConfig& net = options.network;
    if (!net.profile.empty()) {
      if (Status loaded = fastdds::check(
              factory->load_XML_profiles_file(net.profile),
              "Fast DDS could not load --dds-profile " + net.profile + " (its XML errors are printed above)");
          !loaded)
        return loaded;
      factory->set_default_participant_qos(f::PARTICIPANT_QOS_DEFAULT);  // the file's default profile
    }
    f::DomainParticipantQos qos = factory->get_default_participant_qos();
    qos.name(options.name.empty() ? "pursuit" : options.name);
    serveTypes(qos);
    if (Status applied = applyNetwork(net, qos); !applied) return applied;
    applySecurity(options.security, qos);
    auto participant = fastdds::own(
        factory->create_participant(options.domain, qos),
        "Fast DDS refused to create a participant on domain " + std::to_string(options.domain) +
            (options.security.enabled() ? " (with --secure: its security errors are printed above)" : ""));
    if (!participant) return participant.error();
    participant_ = std::move(participant).value();
    const std::string refused = "Fast DDS refused to create a publisher or subscriber";
    auto publisher = fastdds::own<fastdds::PublisherPtr>(
        participant_->create_publisher(f::PUBLISHER_QOS_DEFAULT), participant_.get(), refused);
    auto subscriber = fastdds::own<fastdds::SubscriberPtr>(
        participant_->create_subscriber(f::SUBSCRIBER_QOS_DEFAULT), participant_.get(), refused);
    if (!publisher) return publisher.error();
    if (!subscriber) return subscriber.error();
    publisher_ = std::move(publisher).value();
    subscriber_ = std::move(subscriber).value();
    const auto self = participant_->guid().guidPrefix;
    namespace w = ::pursuit;  // the generated wire types
    Status added = add<w::GridMap, w::GridMapPubSubType>(Topic::kMap, options, self);
    if (added) added = add<w::WorldState, w::WorldStatePubSubType>(Topic::kState, options, self);
    if (added) added = add<w::MoveIntent, w::MoveIntentPubSubType>(Topic::kIntent, options, self);
    if (added) added = add<w::SkillAdvert, w::SkillAdvertPubSubType>(Topic::kAdvert, options, self);
    if (added) added = add<w::RoleProposal, w::RoleProposalPubSubType>(Topic::kProposal, options, self);
    if (added) added = add<w::RoleCommit, w::RoleCommitPubSubType>(Topic::kCommit, options, self);
    if (added) added = add<w::AgentStatus, w::AgentStatusPubSubType>(Topic::kStatus, options, self);
    return added;
  }

  void flush(std::chrono::milliseconds timeout) override {
    const auto deadline = Clock::now() + timeout;  // one deadline for every writer, not one each
    for (const auto& w : writers_)
      if (w && w->get_qos().reliability().kind == f::RELIABLE_RELIABILITY_QOS)
        w->wait_for_acknowledgments(durationOf(deadline - Clock::now()));
  }

  std::size_t matchedReaders(Topic topic) const override {
    const auto& w = writers_[static_cast<std::size_t>(topic)];
    f::PublicationMatchedStatus status;
    if (!w || w->get_publication_matched_status(status) != ReturnCode_t::RETCODE_OK) return 0;
    return static_cast<std::size_t>(std::max(status.current_count, 0));
  }

 private:
  bool writes(Topic t) const override { return writers_[static_cast<std::size_t>(t)] != nullptr; }

  Status write(const Message& message) override {
    const auto t = static_cast<std::size_t>(topicOf(message));
    return std::visit(
        [&](const auto& m) -> Status {
          auto wire = fastdds::toWire(m);
          if (writers_[t]->write(&wire)) return {};
          const std::string topic(topicName(topicOf(message)));
          spdlog::warn("fastdds: write on {} failed", topic);
          return Error{"fastdds: write on " + topic + " failed"};
        },
        message);
  }

  template <typename Wire, typename PubSub>
  Status add(Topic t, const DdsOptions& options, const eprosima::fastrtps::rtps::GuidPrefix_t& self) {
    // Not even the topic when this endpoint neither reads nor writes it: under DDS Security a topic outside
    // the permissions is refused.
    if (!options.writes.has(t) && !options.topics.has(t)) return {};
    const auto i = static_cast<std::size_t>(t);
    f::TypeSupport type(new fastdds::CheckedType<PubSub>());  // a malformed sample is dropped, not thrown
    announceTypeIdentifier(*type);
    if (Status registered = fastdds::check(type.register_type(participant_.get()),
                                           "Fast DDS refused to register type " + type.get_type_name());
        !registered)
      return registered;
    const std::string name(topicName(t));
    auto topic = fastdds::own<fastdds::TopicPtr>(
        participant_->create_topic(name, type.get_type_name(), f::TOPIC_QOS_DEFAULT), participant_.get(),
        "Fast DDS refused to create topic " + name);
    if (!topic) return topic.error();
    topics_[i] = std::move(topic).value();
    // From the profile's default data_writer (a <times> it sets is kept), else Fast DDS's defaults.
    f::DataWriterQos wq = publisher_->get_default_datawriter_qos();
    f::DataReaderQos rq = subscriber_->get_default_datareader_qos();
    applyQos(t, wq, rq);
    if (options.writes.has(t)) {
      auto writer = fastdds::own<fastdds::WriterPtr>(
          publisher_->create_datawriter(topics_[i].get(), wq), publisher_.get(),
          "Fast DDS refused to create a writer on " + name +
              (options.security.enabled() ? " (the permissions do not let this identity publish it)" : ""));
      if (!writer) return writer.error();
      writers_[i] = std::move(writer).value();
    }
    if (options.topics.has(t)) {
      listeners_[i] = std::make_unique<Listener<Wire>>(inbox_, self);
      auto reader = fastdds::own<fastdds::ReaderPtr>(
          subscriber_->create_datareader(topics_[i].get(), rq, listeners_[i].get()), subscriber_.get(),
          "Fast DDS refused to create a reader on " + name +
              (options.security.enabled() ? " (the permissions do not let this identity subscribe to it)"
                                          : ""));
      if (!reader) return reader.error();
      readers_[i] = std::move(reader).value();
    }
    return {};
  }

  // Destroyed bottom up: readers (before their listeners), writers, topics, publisher and subscriber, and
  // the participant last.
  fastdds::ParticipantPtr participant_;
  fastdds::PublisherPtr publisher_;
  fastdds::SubscriberPtr subscriber_;
  std::array<fastdds::TopicPtr, kTopicCount> topics_;
  std::array<fastdds::WriterPtr, kTopicCount> writers_;
  std::array<std::unique_ptr<f::DataReaderListener>, kTopicCount> listeners_;
  std::array<fastdds::ReaderPtr, kTopicCount> readers_;
};

}  // namespace

std::string ddsVendor() { return std::string("fastdds ") + FASTRTPS_VERSION_STR; }

std::unique_ptr<detail::DdsBackend> detail::newDdsBackend() { return std::make_unique<FastDdsBus>(); }

}  // namespace pursuit::dds
