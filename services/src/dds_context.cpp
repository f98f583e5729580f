// Fast DDS backend: the process context (one DomainParticipant) and its discovery listener.
#include "dds_impl.hpp"

namespace pronk::services {

// ------------------------------------------------------------------ context

struct Context::Listener : public fdds::DomainParticipantListener {
  explicit Listener(GraphCache* g) : graph(g) {}
  // WriterProxyData / ReaderProxyData: the same fields for both kinds of endpoint.
  template <class ProxyData>
  static EndpointInfo endpointFrom(const ProxyData& d, bool is_writer) {
    EndpointInfo e;
    e.dds_topic = d.topicName().to_string();
    e.ros_name = ddsToRosName(e.dds_topic);
    e.dds_type = d.typeName().to_string();
    e.ros_type = msgs::ddsToRosTypeName(e.dds_type);
    e.is_writer = is_writer;
    e.qos = qosFrom(d.m_qos);
    e.guid = guidToString(d.guid());
    return e;
  }
  void on_publisher_discovery(fdds::DomainParticipant*,
                              frtps::WriterDiscoveryInfo&& info) override {
    graph->update(endpointFrom(info.info, true),
                  info.status != frtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               frtps::ReaderDiscoveryInfo&& info) override {
    graph->update(endpointFrom(info.info, false),
                  info.status != frtps::ReaderDiscoveryInfo::REMOVED_READER);
  }
  void on_participant_discovery(fdds::DomainParticipant*,
                                frtps::ParticipantDiscoveryInfo&& info) override {
    // A dropped participant (lease expired, e.g. kill -9) takes its endpoints with it.
    if (info.status == frtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
        info.status == frtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      std::ostringstream os;
      os << info.info.m_guid.guidPrefix;
      graph->removeParticipant(os.str());
    }
  }
  GraphCache* graph;
};

namespace {
std::mutex g_context_mutex;
std::weak_ptr<Context> g_context;
}  // namespace

std::shared_ptr<Context> Context::global(const ContextOptions& options) {
  std::lock_guard<std::mutex> lock(g_context_mutex);
  auto ctx = g_context.lock();
  if (!ctx) {
    ctx = std::make_shared<Context>(options);
    g_context = ctx;
  }
  return ctx;
}

void Context::shutdownGlobal() {
  std::lock_guard<std::mutex> lock(g_context_mutex);
  g_context.reset();
}

Context::Context(const ContextOptions& options) {
  domain_id_ = options.domain_id ? *options.domain_id : domainIdFromEnvironment();
  if (domain_id_ < 0 || domain_id_ > 232) {
    throw std::invalid_argument("domain id " + std::to_string(domain_id_) +
                                " is out of range [0, 232]");
  }
  const DiscoveryRange range =
      options.localhost_only
          ? (*options.localhost_only ? DiscoveryRange::kLocalhost : DiscoveryRange::kSubnet)
          : discoveryRangeFromEnvironment();
  localhost_only_ = range == DiscoveryRange::kLocalhost;
  graph_ = std::make_unique<GraphCache>();
  listener_ = std::make_unique<Listener>(graph_.get());

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Fast DDS reads FASTRTPS_DEFAULT_PROFILES_FILE (or ./DEFAULT_FASTRTPS_PROFILES.xml) lazily, in
  // create_participant(); the QoS passed there explicitly would be the built-in default and the
  // XML transports, discovery and security properties would be ignored. Load it first.
  if (factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(
        "cannot load the Fast DDS XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE)");
  }
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();  // XML default profile
  if (localhost_only_) applyLocalhostOnly(qos, options.shared_memory);
  if (range == DiscoveryRange::kOff) {
    // rmw_fastrtps (participant.cpp): room for the local participant only, no multicast
    // metatraffic; nodes of this process still talk to each other.
    qos.allocation().participants.initial = 1;
    qos.allocation().participants.maximum = 1;
    qos.allocation().participants.increment = 0;
    qos.wire_protocol().builtin.metatrafficMulticastLocatorList.clear();
    qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(frtps::Locator_t());
  }
  if (options.lease_duration) {
    auto& disc = qos.wire_protocol().builtin.discovery_config;
    disc.leaseDuration = toDuration(*options.lease_duration);
    disc.leaseDuration_announcementperiod = toDuration(*options.lease_duration / 4);
  }
  const std::string user_data = "enclave=" + options.enclave + ";";
  qos.user_data().data_vec(std::vector<frtps::octet>(user_data.begin(), user_data.end()));
  qos.name(options.enclave);
  // DDS-Security from ROS_SECURITY_* (security.cpp); throws on Enforce without valid artifacts.
  for (const auto& [name, value] :
       securityPropertiesFor(securityOptionsFromEnvironment(), options.enclave)) {
    qos.properties().properties().emplace_back(name, value);
  }
  fdds::StatusMask mask = fdds::StatusMask::none();
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos,
                                             listener_.get(), mask);
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create DDS participant on domain " +
                             std::to_string(domain_id_));
  }
  try {
    discovery_ = std::make_unique<detail::DiscoveryInfoWriter>(
        participant_, options.gid_size ? *options.gid_size : gidSizeFromEnvironment());
  } catch (...) {
    detail::forgetRegistry(participant_);
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw;
  }
}

Context::~Context() {
  discovery_.reset();
  detail::forgetRegistry(participant_);
  if (participant_ != nullptr) {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

}  // namespace pronk::services
