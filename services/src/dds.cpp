// Fast DDS 2.9 backend of the runtime: context (participant), node executor, readers and
// writers, service client core, generic serialized type, graph cache.
// All Fast DDS includes are confined to this translation unit (plus lifecycle.cpp via node.hpp).
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/rtps/common/WriteParams.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "dds_internal.hpp"
#include "pronk/msgs/type_registry.hpp"
#include "pronk/runtime/discovery_info.hpp"
#include "pronk/runtime/discovery_range.hpp"
#include "pronk/runtime/generic.hpp"
#include "pronk/runtime/graph.hpp"
#include "pronk/runtime/malformed.hpp"
#include "pronk/runtime/names.hpp"
#include "pronk/runtime/node.hpp"
#include "pronk/runtime/ros_args.hpp"
#include "pronk/runtime/security.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace pronk::rt {

// ------------------------------------------------------------------ environment

int parseDomainId(const std::string& text) {
  const std::string what = "ROS_DOMAIN_ID: '" + text + "' ";
  if (text.empty())
    throw std::invalid_argument(what + "is empty (expected an integer in [0, 232])");
  for (char c : text) {
    if (c < '0' || c > '9') throw std::invalid_argument(what + "is not an integer in [0, 232]");
  }
  if (text.size() > 4) throw std::invalid_argument(what + "is out of range [0, 232]");
  const int v = std::stoi(text);
  if (v > 232) throw std::invalid_argument(what + "is out of range [0, 232]");
  return v;
}

int domainIdFromEnvironment() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  return parseDomainId(env);
}

std::optional<DiscoveryRange> parseDiscoveryRange(const std::string& v) {
  if (v.empty()) return std::nullopt;
  if (v == "LOCALHOST") return DiscoveryRange::kLocalhost;
  if (v == "SUBNET" || v == "SYSTEM_DEFAULT") return DiscoveryRange::kSubnet;
  if (v == "OFF") return DiscoveryRange::kOff;
  throw std::invalid_argument("ROS_AUTOMATIC_DISCOVERY_RANGE: '" + v +
                              "' is not LOCALHOST, SUBNET, OFF or SYSTEM_DEFAULT");
}

DiscoveryRange discoveryRangeFromEnvironment() {
  auto is1 = [](const char* name) {
    const char* env = std::getenv(name);
    return env != nullptr && std::string(env) == "1";
  };
  if (is1("PRONK_LOCALHOST_ONLY")) return DiscoveryRange::kLocalhost;
  const char* range = std::getenv("ROS_AUTOMATIC_DISCOVERY_RANGE");
  if (auto r = parseDiscoveryRange(range == nullptr ? "" : range)) return *r;
  return is1("ROS_LOCALHOST_ONLY") ? DiscoveryRange::kLocalhost : DiscoveryRange::kSubnet;
}

bool localhostOnlyFromEnvironment() {
  return discoveryRangeFromEnvironment() == DiscoveryRange::kLocalhost;
}

void applyLocalhostOnly(fdds::DomainParticipantQos& qos, bool shared_memory) {
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  transport.user_transports.clear();
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = 32;
  transport.user_transports.push_back(udp);
  if (shared_memory) {
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  }
  frtps::Locator_t loopback;
  loopback.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loopback, 127, 0, 0, 1);
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(loopback);  // suppresses 239.255.0.1
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(loopback);
  builtin.avoid_builtin_multicast = true;
  // User traffic: default unicast locators of each transport (127.0.0.1 for UDP, SHM segment).
}

// ------------------------------------------------------------------ malformed payloads

namespace {
std::mutex g_malformed_mutex;
std::map<std::string, std::shared_ptr<std::atomic<uint64_t>>>& malformedCounters() {
  static std::map<std::string, std::shared_ptr<std::atomic<uint64_t>>> m;
  return m;
}
std::shared_ptr<std::atomic<uint64_t>> malformedCounter(const std::string& type_name) {
  std::lock_guard<std::mutex> lock(g_malformed_mutex);
  auto& p = malformedCounters()[type_name];
  if (!p) p = std::make_shared<std::atomic<uint64_t>>(0);
  return p;
}

/// Delegates to the generated type; counts payloads that do not deserialize (a throw counts too:
/// a hostile length field must not escape into Fast DDS' receive thread).
class CountingType : public fdds::TopicDataType {
 public:
  explicit CountingType(fdds::TopicDataType* inner)
      : inner_(inner), count_(malformedCounter(inner->getName())) {
    setName(inner->getName());
    m_typeSize = inner->m_typeSize;
    m_isGetKeyDefined = inner->m_isGetKeyDefined;
    auto_fill_type_object(inner->auto_fill_type_object());
    auto_fill_type_information(inner->auto_fill_type_information());
    if (inner->type_identifier()) type_identifier(inner->type_identifier());
    if (inner->type_object()) type_object(inner->type_object());
    if (inner->type_information()) type_information(inner->type_information());
  }
  bool serialize(void* data, frtps::SerializedPayload_t* payload) override {
    return inner_->serialize(data, payload);
  }
  bool deserialize(frtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = inner_->deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    if (!ok) count_->fetch_add(1, std::memory_order_relaxed);
    return ok;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return inner_->getSerializedSizeProvider(data);
  }
  void* createData() override { return inner_->createData(); }
  void deleteData(void* data) override { inner_->deleteData(data); }
  bool getKey(void* data, frtps::InstanceHandle_t* handle, bool force_md5) override {
    return inner_->getKey(data, handle, force_md5);
  }
  bool is_bounded() const override { return inner_->is_bounded(); }
  bool is_plain() const override { return inner_->is_plain(); }
  bool construct_sample(void* memory) const override { return inner_->construct_sample(memory); }

 private:
  std::unique_ptr<fdds::TopicDataType> inner_;
  std::shared_ptr<std::atomic<uint64_t>> count_;
};
}  // namespace

uint64_t malformedSamples(const std::string& dds_type_name) {
  std::lock_guard<std::mutex> lock(g_malformed_mutex);
  auto it = malformedCounters().find(dds_type_name);
  return it == malformedCounters().end() ? 0 : it->second->load();
}

// ------------------------------------------------------------------ graph cache

namespace {
std::string guidToString(const frtps::GUID_t& g) {
  std::ostringstream os;
  os << g;
  return os.str();
}

std::array<uint8_t, 16> guidBytes(const frtps::GUID_t& g) {
  std::array<uint8_t, 16> out{};
  std::memcpy(out.data(), g.guidPrefix.value, 12);
  std::memcpy(out.data() + 12, g.entityId.value, 4);
  return out;
}

frtps::GUID_t guidFromBytes(const std::array<uint8_t, 16>& b) {
  frtps::GUID_t g;
  std::memcpy(g.guidPrefix.value, b.data(), 12);
  std::memcpy(g.entityId.value, b.data() + 12, 4);
  return g;
}

SampleId toSampleId(const frtps::SampleIdentity& s) {
  SampleId id;
  id.guid = guidBytes(s.writer_guid());
  id.sequence_number = s.sequence_number().to64long();
  return id;
}

frtps::SampleIdentity fromSampleId(const SampleId& id) {
  frtps::SampleIdentity s;
  s.writer_guid(guidFromBytes(id.guid));
  frtps::SequenceNumber_t sn;
  sn.high = static_cast<int32_t>(id.sequence_number >> 32);
  sn.low = static_cast<uint32_t>(id.sequence_number & 0xffffffffu);
  s.sequence_number(sn);
  return s;
}

std::chrono::nanoseconds fromDuration(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return kInfiniteDuration;
  return std::chrono::seconds(d.seconds) + std::chrono::nanoseconds(d.nanosec);
}

eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds d) {
  if (d == kInfiniteDuration) return eprosima::fastrtps::c_TimeInfinite;
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(d);
  return {static_cast<int32_t>(s.count()), static_cast<uint32_t>((d - s).count())};
}

// Announced QoS of a remote endpoint (WriterQos / ReaderQos of the discovery data). The history
// depth is not announced: depth 0, as rmw reports it.
template <class EndpointQos>
Qos qosFrom(const EndpointQos& e) {
  Qos q;
  q.reliability = e.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS ? Reliability::kReliable
                                                                         : Reliability::kBestEffort;
  q.durability = e.m_durability.kind == fdds::VOLATILE_DURABILITY_QOS ? Durability::kVolatile
                                                                      : Durability::kTransientLocal;
  q.depth = 0;
  q.deadline = fromDuration(e.m_deadline.period);
  q.lifespan = fromDuration(e.m_lifespan.duration);
  q.liveliness = e.m_liveliness.kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS
                     ? Liveliness::kManualByTopic
                     : Liveliness::kAutomatic;
  q.liveliness_lease_duration = fromDuration(e.m_liveliness.lease_duration);
  return q;
}

// deadline / lifespan / liveliness of `q` into a DataWriterQos or DataReaderQos.
template <class EntityQos>
void applyOptionalPolicies(const Qos& q, EntityQos& e) {
  if (q.deadline != kInfiniteDuration) e.deadline().period = toDuration(q.deadline);
  if (q.lifespan != kInfiniteDuration) e.lifespan().duration = toDuration(q.lifespan);
  if (q.liveliness == Liveliness::kManualByTopic)
    e.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  if (q.liveliness_lease_duration != kInfiniteDuration) {
    e.liveliness().lease_duration = toDuration(q.liveliness_lease_duration);
    e.liveliness().announcement_period = toDuration(q.liveliness_lease_duration * 2 / 3);  // rmw
  }
}
}  // namespace

void GraphCache::update(const EndpointInfo& e, bool alive) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (alive) {
      by_guid_[e.guid] = e;
    } else {
      by_guid_.erase(e.guid);
    }
    ++version_;
  }
  cv_.notify_all();
}

void GraphCache::removeParticipant(const std::string& guid_prefix) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string key = guid_prefix + "|";
    for (auto it = by_guid_.begin(); it != by_guid_.end();) {
      it = it->first.compare(0, key.size(), key) == 0 ? by_guid_.erase(it) : std::next(it);
    }
    ++version_;
  }
  cv_.notify_all();
}

uint64_t GraphCache::version() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return version_;
}

std::vector<EndpointInfo> GraphCache::endpoints() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<EndpointInfo> out;
  for (const auto& kv : by_guid_) out.push_back(kv.second);
  return out;
}

std::vector<TopicInfo> GraphCache::topics() const {
  std::map<std::pair<std::string, std::string>, TopicInfo> acc;
  for (const EndpointInfo& e : endpoints()) {
    TopicInfo& t = acc[{e.dds_topic, e.dds_type}];
    t.dds_topic = e.dds_topic;
    t.ros_name = e.ros_name;
    t.dds_type = e.dds_type;
    t.ros_type = e.ros_type;
    if (e.is_writer) {
      ++t.writers;
      t.writer_qos.push_back(e.qos);
    } else {
      ++t.readers;
    }
  }
  std::vector<TopicInfo> out;
  for (auto& kv : acc) out.push_back(kv.second);
  return out;
}

bool GraphCache::waitForWriter(const std::string& dds_topic, std::chrono::milliseconds timeout,
                               EndpointInfo* out) const {
  std::unique_lock<std::mutex> lock(mutex_);
  auto find = [&]() -> const EndpointInfo* {
    for (const auto& kv : by_guid_) {
      if (kv.second.is_writer && kv.second.dds_topic == dds_topic) return &kv.second;
    }
    return nullptr;
  };
  const EndpointInfo* found = nullptr;
  cv_.wait_for(lock, timeout, [&] { return (found = find()) != nullptr; });
  if (found != nullptr && out != nullptr) *out = *found;
  return found != nullptr;
}

// ------------------------------------------------------------------ context

struct Context::Listener : public fdds::DomainParticipantListener {
  explicit Listener(GraphCache* g) : graph(g) {}
  void on_publisher_discovery(fdds::DomainParticipant*,
                              frtps::WriterDiscoveryInfo&& info) override {
    EndpointInfo e;
    e.dds_topic = info.info.topicName().to_string();
    e.ros_name = ddsToRosName(e.dds_topic);
    e.dds_type = info.info.typeName().to_string();
    e.ros_type = msgs::ddsToRosTypeName(e.dds_type);
    e.is_writer = true;
    e.qos = qosFrom(info.info.m_qos);
    e.guid = guidToString(info.info.guid());
    graph->update(e, info.status != frtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               frtps::ReaderDiscoveryInfo&& info) override {
    EndpointInfo e;
    e.dds_topic = info.info.topicName().to_string();
    e.ros_name = ddsToRosName(e.dds_topic);
    e.dds_type = info.info.typeName().to_string();
    e.ros_type = msgs::ddsToRosTypeName(e.dds_type);
    e.is_writer = false;
    e.qos = qosFrom(info.info.m_qos);
    e.guid = guidToString(info.info.guid());
    graph->update(e, info.status != frtps::ReaderDiscoveryInfo::REMOVED_READER);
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

namespace detail {
void forgetRegistry(fdds::DomainParticipant* p);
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

// ------------------------------------------------------------------ node impl

namespace detail {

/// Per-process registry of types and topics (one registration per name per participant).
struct TopicRegistry {
  std::mutex mutex;
  struct TypeEntry {
    fdds::TypeSupport support;
    bool generic;
  };
  std::map<std::string, TypeEntry> types;
  struct TopicEntry {
    fdds::Topic* topic;
    int refs;
  };
  std::map<std::string, TopicEntry> topics;
};

namespace {
std::mutex g_registry_mutex;
std::map<fdds::DomainParticipant*, std::shared_ptr<TopicRegistry>> g_registries;
}  // namespace

void forgetRegistry(fdds::DomainParticipant* p) {
  std::lock_guard<std::mutex> lock(g_registry_mutex);
  g_registries.erase(p);
}

std::shared_ptr<TopicRegistry> registryFor(fdds::DomainParticipant* p) {
  std::lock_guard<std::mutex> lock(g_registry_mutex);
  auto& reg = g_registries[p];
  if (!reg) reg = std::make_shared<TopicRegistry>();
  return reg;
}

fdds::Topic* acquireTopicIn(TopicRegistry& reg, fdds::DomainParticipant* participant,
                            const std::string& dds_topic, fdds::TopicDataType* type, bool generic) {
  std::lock_guard<std::mutex> lock(reg.mutex);
  const std::string type_name = type->getName();
  auto t = reg.types.find(type_name);
  if (t == reg.types.end()) {
    // TypeSupport takes ownership: give it a fresh instance of the same type.
    fdds::TopicDataType* copy = nullptr;
    if (generic) {
      copy = makeSerializedType(type_name);
    } else if (const msgs::TypeInfo* info = msgs::findType(type_name)) {
      copy = new CountingType(info->create_type_support());
    } else {
      throw std::logic_error("type " + type_name + " is not a pronk message type");
    }
    fdds::TypeSupport support(copy);
    if (support.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + type_name);
    }
    t = reg.types.emplace(type_name, TopicRegistry::TypeEntry{support, generic}).first;
  } else if (t->second.generic != generic) {
    throw std::logic_error("type " + type_name +
                           " is used both typed and generic (serialized) in one process");
  }
  auto it = reg.topics.find(dds_topic);
  if (it != reg.topics.end()) {
    if (it->second.topic->get_type_name() != type_name) {
      throw std::invalid_argument("topic " + dds_topic + " already exists with type " +
                                  it->second.topic->get_type_name() + ", not " + type_name);
    }
    ++it->second.refs;
    return it->second.topic;
  }
  fdds::Topic* topic = participant->create_topic(dds_topic, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("cannot create topic " + dds_topic);
  reg.topics[dds_topic] = {topic, 1};
  return topic;
}

void releaseTopicIn(TopicRegistry& reg, fdds::DomainParticipant* participant, fdds::Topic* topic) {
  std::lock_guard<std::mutex> lock(reg.mutex);
  for (auto it = reg.topics.begin(); it != reg.topics.end(); ++it) {
    if (it->second.topic == topic) {
      if (--it->second.refs == 0) {
        participant->delete_topic(topic);
        reg.topics.erase(it);
      }
      return;
    }
  }
}

struct NodeImpl {
  std::string name, ns, fq_name;
  Logger logger{""};
  std::shared_ptr<Context> context;
  std::shared_ptr<TopicRegistry> registry;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;

  // executor
  std::recursive_mutex dispatch_mutex;
  std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::deque<uint64_t> queue;
  std::set<uint64_t> queued;
  std::unordered_map<uint64_t, std::function<void()>> handlers;
  uint64_t next_id = 1;
  bool stop = false;
  bool inline_dispatch = false;  // NodeOptions::dispatch == Dispatch::kInline
  uint64_t discovery_id = 0;     // this node in the context's ros_discovery_info
  std::thread thread;

  uint64_t addHandler(std::function<void()> fn) {
    std::lock_guard<std::recursive_mutex> d(dispatch_mutex);
    std::lock_guard<std::mutex> lock(queue_mutex);
    const uint64_t id = next_id++;
    handlers[id] = std::move(fn);
    return id;
  }
  void removeHandler(uint64_t id) {
    std::lock_guard<std::recursive_mutex> d(dispatch_mutex);
    std::lock_guard<std::mutex> lock(queue_mutex);
    handlers.erase(id);
  }
  void notify(uint64_t id) {
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      if (!queued.insert(id).second) return;
      queue.push_back(id);
    }
    queue_cv.notify_one();
  }
  // Runs handler `id` on the calling (Fast DDS receive) thread when inline dispatch is on and no
  // callback of this node is running; false = the caller queues it for the executor instead.
  // Never nests: a callback that publishes to a reader of this process (intra-process delivery
  // runs on the writing thread) queues instead of recursing into dispatch_mutex.
  bool tryRunInline(uint64_t id) {
    if (!inline_dispatch || t_dispatching) return false;
    std::unique_lock<std::recursive_mutex> d(dispatch_mutex, std::try_to_lock);
    if (!d.owns_lock()) return false;
    std::function<void()>* fn = nullptr;
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      auto it = handlers.find(id);
      if (it == handlers.end()) return true;  // removed meanwhile
      fn = &it->second;                       // stable: handlers change only under dispatch_mutex
    }
    invoke(*fn);
    return true;
  }
  void invoke(const std::function<void()>& fn) {
    t_dispatching = true;
    try {
      fn();
    } catch (const std::exception& e) {
      logger.error(std::string("callback failed: ") + e.what());
    }
    t_dispatching = false;
  }
  static thread_local bool t_dispatching;

  void run() {
    for (;;) {
      uint64_t id;
      {
        std::unique_lock<std::mutex> lock(queue_mutex);
        queue_cv.wait(lock, [&] { return stop || !queue.empty(); });
        if (stop) return;
        id = queue.front();
        queue.pop_front();
        queued.erase(id);
      }
      std::lock_guard<std::recursive_mutex> d(dispatch_mutex);
      const std::function<void()>* fn = nullptr;
      {
        std::lock_guard<std::mutex> lock(queue_mutex);
        auto it = handlers.find(id);
        if (it == handlers.end()) continue;
        fn = &it->second;  // stable: handlers change only under dispatch_mutex
      }
      invoke(*fn);
    }
  }

  fdds::Topic* acquireTopic(const std::string& dds_topic, fdds::TopicDataType* type, bool generic) {
    return acquireTopicIn(*registry, context->participant(), dds_topic, type, generic);
  }
  void releaseTopic(fdds::Topic* topic) {
    releaseTopicIn(*registry, context->participant(), topic);
  }
  // ros_discovery_info bookkeeping of this node's readers and writers
  void addEndpoint(const std::array<uint8_t, 16>& guid, bool is_writer) {
    if (auto* d = context->discoveryInfo()) d->addEndpoint(discovery_id, guid, is_writer);
  }
  void removeEndpoint(const std::array<uint8_t, 16>& guid, bool is_writer) {
    if (auto* d = context->discoveryInfo()) d->removeEndpoint(discovery_id, guid, is_writer);
  }

  ~NodeImpl() {
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      stop = true;
    }
    queue_cv.notify_all();
    if (thread.joinable()) {
      if (thread.get_id() == std::this_thread::get_id()) {
        thread.detach();  // last owner released from inside a callback
      } else {
        thread.join();
      }
    }
    if (discovery_id != 0) context->discoveryInfo()->removeNode(discovery_id);
    if (publisher != nullptr) context->participant()->delete_publisher(publisher);
    if (subscriber != nullptr) context->participant()->delete_subscriber(subscriber);
  }
};

thread_local bool NodeImpl::t_dispatching = false;

std::shared_ptr<NodeImpl> nodeImpl(const Node& node) { return node.impl_; }
void logCallbackError(const std::shared_ptr<NodeImpl>& node, const std::string& what) {
  node->logger.error(what);
}

namespace {
// Writer and reader QoS start from the XML default profile (FASTRTPS_DEFAULT_PROFILES_FILE, via
// the publisher's / subscriber's defaults). Reliability, durability and history always come from
// `q` (as in rmw); pronk's own transport-level choices (publish mode, data sharing, memory policy,
// heartbeat) apply only where the XML left Fast DDS's built-in default.
fdds::DataWriterQos writerQos(const Qos& q, const fdds::DataWriterQos& xml) {
  q.validate();
  const fdds::DataWriterQos& builtin = fdds::DATAWRITER_QOS_DEFAULT;
  fdds::DataWriterQos w = xml;
  w.reliability().kind = q.reliability == Reliability::kReliable
                             ? fdds::RELIABLE_RELIABILITY_QOS
                             : fdds::BEST_EFFORT_RELIABILITY_QOS;
  w.durability().kind = q.durability == Durability::kTransientLocal
                            ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : fdds::VOLATILE_DURABILITY_QOS;
  w.history().kind =
      q.history == History::kKeepAll ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  w.history().depth = q.history == History::kKeepAll ? 1 : q.depth;
  if (xml.endpoint().history_memory_policy == builtin.endpoint().history_memory_policy)
    w.endpoint().history_memory_policy = frtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (xml.publish_mode().kind == builtin.publish_mode().kind)
    w.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  if (xml.data_sharing() == builtin.data_sharing()) w.data_sharing().off();
  if (xml.reliable_writer_qos().times.heartbeatPeriod ==
      builtin.reliable_writer_qos().times.heartbeatPeriod)
    w.reliable_writer_qos().times.heartbeatPeriod = {0, 100000000};  // 100 ms
  applyOptionalPolicies(q, w);
  return w;
}
fdds::DataReaderQos readerQos(const Qos& q, const fdds::DataReaderQos& xml) {
  q.validate();
  const fdds::DataReaderQos& builtin = fdds::DATAREADER_QOS_DEFAULT;
  fdds::DataReaderQos r = xml;
  r.reliability().kind = q.reliability == Reliability::kReliable
                             ? fdds::RELIABLE_RELIABILITY_QOS
                             : fdds::BEST_EFFORT_RELIABILITY_QOS;
  r.durability().kind = q.durability == Durability::kTransientLocal
                            ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : fdds::VOLATILE_DURABILITY_QOS;
  r.history().kind =
      q.history == History::kKeepAll ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  r.history().depth = q.history == History::kKeepAll ? 1 : q.depth;
  if (xml.endpoint().history_memory_policy == builtin.endpoint().history_memory_policy)
    r.endpoint().history_memory_policy = frtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (xml.data_sharing() == builtin.data_sharing()) r.data_sharing().off();
  applyOptionalPolicies(q, r);
  return r;
}
}  // namespace

// ------------------------------------------------------------------ writer

struct WriterBase::Impl : public fdds::DataWriterListener {
  std::shared_ptr<NodeImpl> node;
  std::string dds_topic;
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  std::set<std::array<uint8_t, 16>> matched;

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      frtps::GUID_t g = frtps::iHandle2GUID(s.last_subscription_handle);
      if (s.current_count_change > 0) {
        matched.insert(guidBytes(g));
      } else if (s.current_count_change < 0) {
        matched.erase(guidBytes(g));
      }
    }
    cv.notify_all();
  }
};

WriterBase::WriterBase(std::shared_ptr<NodeImpl> node, const std::string& dds_topic,
                       fdds::TopicDataType* type, const Qos& qos, bool generic)
    : impl_(std::make_unique<Impl>()) {
  impl_->node = std::move(node);
  impl_->dds_topic = dds_topic;
  impl_->topic = impl_->node->acquireTopic(dds_topic, type, generic);
  impl_->writer = impl_->node->publisher->create_datawriter(
      impl_->topic, writerQos(qos, impl_->node->publisher->get_default_datawriter_qos()),
      impl_.get(), fdds::StatusMask::publication_matched());
  if (impl_->writer == nullptr) {
    impl_->node->releaseTopic(impl_->topic);
    throw std::runtime_error("cannot create writer on " + dds_topic);
  }
  impl_->node->addEndpoint(guidBytes(impl_->writer->guid()), true);
}

WriterBase::~WriterBase() {
  impl_->node->removeEndpoint(guidBytes(impl_->writer->guid()), true);
  impl_->writer->set_listener(nullptr);
  impl_->node->publisher->delete_datawriter(impl_->writer);
  impl_->node->releaseTopic(impl_->topic);
}

bool WriterBase::write(void* sample, const SampleId* related, SampleId* assigned) {
  if (related == nullptr && assigned == nullptr) return impl_->writer->write(sample);
  frtps::WriteParams params;
  if (related != nullptr) params.related_sample_identity(fromSampleId(*related));
  const bool ok = impl_->writer->write(sample, params);
  if (ok && assigned != nullptr) *assigned = toSampleId(params.sample_identity());
  return ok;
}

int WriterBase::matchedReaders() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return static_cast<int>(impl_->matched.size());
}

bool WriterBase::waitForReaders(int n, std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->cv.wait_for(lock, timeout,
                            [&] { return static_cast<int>(impl_->matched.size()) >= n; });
}

bool WriterBase::isMatched(const std::array<uint8_t, 16>& reader_guid) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->matched.count(reader_guid) > 0;
}

bool WriterBase::waitForAcknowledgments(std::chrono::nanoseconds timeout) const {
  return impl_->writer->wait_for_acknowledgments(toDuration(timeout)) == ReturnCode_t::RETCODE_OK;
}

std::array<uint8_t, 16> WriterBase::guid() const { return guidBytes(impl_->writer->guid()); }
const std::string& WriterBase::ddsTopic() const { return impl_->dds_topic; }

// ------------------------------------------------------------------ reader

struct ReaderBase::Impl : public fdds::DataReaderListener {
  std::shared_ptr<NodeImpl> node;
  std::string dds_topic;
  fdds::Topic* topic = nullptr;
  fdds::DataReader* reader = nullptr;
  uint64_t handler_id = 0;
  std::atomic<bool> enabled{false};
  std::function<void()> on_listener;  // when callbacks run directly on the listener thread
  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  int matched = 0;
  uint64_t data_events = 0;

  std::mutex listener_mutex;  // held while a listener-thread callback runs

  void on_data_available(fdds::DataReader*) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++data_events;
    }
    cv.notify_all();
    std::lock_guard<std::mutex> guard(listener_mutex);
    if (!enabled.load()) return;  // enable() dispatches whatever arrived before
    if (on_listener) {
      on_listener();
    } else if (handler_id != 0 && !node->tryRunInline(handler_id)) {
      node->notify(handler_id);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      matched = s.current_count;
    }
    cv.notify_all();
  }
};

ReaderBase::ReaderBase(std::shared_ptr<NodeImpl> node, const std::string& dds_topic,
                       fdds::TopicDataType* type, const Qos& qos, bool generic,
                       std::function<void()> on_data, bool on_listener_thread)
    : impl_(std::make_unique<Impl>()) {
  impl_->node = std::move(node);
  impl_->dds_topic = dds_topic;
  if (on_data) {
    if (on_listener_thread) {
      impl_->on_listener = std::move(on_data);
    } else {
      impl_->handler_id = impl_->node->addHandler(std::move(on_data));
    }
  }
  impl_->topic = impl_->node->acquireTopic(dds_topic, type, generic);
  impl_->reader = impl_->node->subscriber->create_datareader(
      impl_->topic, readerQos(qos, impl_->node->subscriber->get_default_datareader_qos()),
      impl_.get(), fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
  if (impl_->reader == nullptr) {
    impl_->node->releaseTopic(impl_->topic);
    if (impl_->handler_id != 0) impl_->node->removeHandler(impl_->handler_id);
    throw std::runtime_error("cannot create reader on " + dds_topic);
  }
  impl_->node->addEndpoint(guidBytes(impl_->reader->guid()), false);
}

void ReaderBase::disable() {
  std::lock_guard<std::mutex> guard(impl_->listener_mutex);
  impl_->enabled.store(false);
}

void ReaderBase::enable() {
  std::lock_guard<std::mutex> guard(impl_->listener_mutex);
  impl_->enabled.store(true);
  // Samples that arrived before (e.g. transient local history) are dispatched now.
  if (impl_->on_listener) {
    impl_->on_listener();
  } else if (impl_->handler_id != 0) {
    impl_->node->notify(impl_->handler_id);
  }
}

ReaderBase::~ReaderBase() {
  disable();
  impl_->node->removeEndpoint(guidBytes(impl_->reader->guid()), false);
  impl_->reader->set_listener(nullptr);
  if (impl_->handler_id != 0) impl_->node->removeHandler(impl_->handler_id);
  impl_->node->subscriber->delete_datareader(impl_->reader);
  impl_->node->releaseTopic(impl_->topic);
}

bool ReaderBase::take(void* sample, MessageInfo* info, SampleId* id, SampleId* related) {
  fdds::SampleInfo si;
  while (impl_->reader->take_next_sample(sample, &si) == ReturnCode_t::RETCODE_OK) {
    if (!si.valid_data) continue;
    if (info != nullptr) {
      info->source_timestamp_ns = si.source_timestamp.to_ns();
      info->reception_timestamp_ns = si.reception_timestamp.to_ns();
    }
    if (id != nullptr) *id = toSampleId(si.sample_identity);
    if (related != nullptr) *related = toSampleId(si.related_sample_identity);
    return true;
  }
  return false;
}

int ReaderBase::matchedWriters() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->matched;
}

bool ReaderBase::waitForWriters(int n, std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->cv.wait_for(lock, timeout, [&] { return impl_->matched >= n; });
}

bool ReaderBase::waitForData(std::chrono::nanoseconds timeout) {
  if (impl_->reader->get_unread_count() > 0) return true;
  std::unique_lock<std::mutex> lock(impl_->mutex);
  const uint64_t seen = impl_->data_events;
  impl_->cv.wait_for(lock, timeout, [&] {
    return impl_->data_events != seen || impl_->reader->get_unread_count() > 0;
  });
  return impl_->reader->get_unread_count() > 0;
}

std::array<uint8_t, 16> ReaderBase::guid() const { return guidBytes(impl_->reader->guid()); }
const std::string& ReaderBase::ddsTopic() const { return impl_->dds_topic; }

std::string resolveTopic(const Node& node, const std::string& name) { return node.resolve(name); }

// ------------------------------------------------------------------ client core

struct ClientCore::Impl {
  std::shared_ptr<NodeImpl> node;
  std::string name;
  std::function<void*()> make_res;
  std::function<void(void*)> free_res;
  std::unique_ptr<WriterBase> writer;
  std::unique_ptr<ReaderBase> reader;
  std::mutex mutex;
  std::condition_variable cv;
  struct Pending {
    void* response = nullptr;
    bool done = false;
  };
  std::map<int64_t, Pending*> pending;
  std::mutex send_mutex;

  void onReply() {
    for (;;) {
      void* res = make_res();
      SampleId id, related;
      if (!reader->take(res, nullptr, &id, &related)) {
        free_res(res);
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      auto it = pending.end();
      if (related.guid == writer->guid()) it = pending.find(related.sequence_number);
      if (it == pending.end() || it->second->done) {
        free_res(res);  // reply to another client or to a timed-out call
        continue;
      }
      it->second->response = res;
      it->second->done = true;
      cv.notify_all();
    }
  }
};

ClientCore::ClientCore(std::shared_ptr<NodeImpl> node, const std::string& fq_name,
                       fdds::TopicDataType* req_type, fdds::TopicDataType* res_type,
                       std::function<void*()> make_res, std::function<void(void*)> free_res)
    : impl_(std::make_unique<Impl>()) {
  impl_->node = std::move(node);
  impl_->name = fq_name;
  impl_->make_res = std::move(make_res);
  impl_->free_res = std::move(free_res);
  impl_->writer = std::make_unique<WriterBase>(impl_->node, serviceRequestToDds(fq_name), req_type,
                                               Qos::Services(), false);
  Impl* raw = impl_.get();
  impl_->reader = std::make_unique<ReaderBase>(
      impl_->node, serviceReplyToDds(fq_name), res_type, Qos::Services(), false,
      [raw] { raw->onReply(); },
      /*on_listener_thread=*/true);
  impl_->reader->enable();
}

ClientCore::~ClientCore() {
  impl_->reader->disable();  // waits for an in-flight onReply
  impl_->reader.reset();
  impl_->writer.reset();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (auto& kv : impl_->pending) {
    if (kv.second->response != nullptr) impl_->free_res(kv.second->response);
  }
}

bool ClientCore::waitForService(std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!impl_->writer->waitForReaders(1, timeout)) return false;
  const auto left = deadline - std::chrono::steady_clock::now();
  return impl_->reader->waitForWriters(1,
                                       std::max(left, std::chrono::steady_clock::duration::zero()));
}

bool ClientCore::call(void* request, void* out, std::function<void(void*, void*)> move_into,
                      std::chrono::nanoseconds timeout, const std::function<bool()>& abort) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!waitForService(timeout)) return false;
  Impl::Pending p;
  SampleId related;
  related.guid = impl_->reader->guid();  // rmw_fastrtps: reply reader GUID in related identity
  related.sequence_number = static_cast<int64_t>(0xffffffff00000000ULL);  // unknown() = {-1, 0}
  {
    // Register under the lock before the reply can arrive: hold `mutex` across the write.
    // `send_mutex` only covers the write: concurrent calls wait for their replies in parallel.
    std::unique_lock<std::mutex> send_lock(impl_->send_mutex);
    std::unique_lock<std::mutex> lock(impl_->mutex);
    SampleId assigned;
    if (!impl_->writer->write(request, &related, &assigned)) return false;
    impl_->pending[assigned.sequence_number] = &p;
    send_lock.unlock();
    bool ok = false;
    if (!abort) {
      ok = impl_->cv.wait_until(lock, deadline, [&] { return p.done; });
    } else {  // poll `abort` every 20 ms while waiting
      while (!(ok = p.done) && std::chrono::steady_clock::now() < deadline && !abort()) {
        impl_->cv.wait_until(
            lock,
            std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(20)),
            [&] { return p.done; });
      }
    }
    impl_->pending.erase(assigned.sequence_number);
    if (!ok) return false;
  }
  move_into(out, p.response);
  impl_->free_res(p.response);
  return true;
}

}  // namespace detail

// ------------------------------------------------------------------ node

Node::Node(const std::string& name, const NodeOptions& options)
    : impl_(std::make_shared<detail::NodeImpl>()) {
  const std::string err = validateNodeName(name);
  if (!err.empty()) throw std::invalid_argument("invalid node name '" + name + "': " + err);
  // --ros-args of init(): the process default namespace for nodes left in "/", then the
  // __ns / __node rules (ros_args.hpp). Without init() nothing changes.
  const RosArgs& ros_args = globalRosArgs();
  std::string ns = options.namespace_.empty() ? "/" : options.namespace_;
  if (ns == "/") ns = processDefaultNamespace();
  ns = remappedNamespace(ros_args, name, ns);
  const std::string final_name = remappedNodeName(ros_args, name);
  if (ns != "/") {
    const std::string nerr = validateFullName(ns);
    if (!nerr.empty()) throw std::invalid_argument("invalid namespace '" + ns + "': " + nerr);
  }
  impl_->name = final_name;
  impl_->ns = ns;
  impl_->fq_name = (ns == "/" ? "" : ns) + "/" + final_name;
  impl_->logger = Logger(final_name);
  impl_->inline_dispatch = options.dispatch == Dispatch::kInline;
  ContextOptions context_options = options.context;
  if (ros_args.enclave && context_options.enclave == "/")
    context_options.enclave = *ros_args.enclave;
  impl_->context = Context::global(context_options);
  impl_->registry = detail::registryFor(impl_->context->participant());
  impl_->publisher = impl_->context->participant()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber =
      impl_->context->participant()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
    throw std::runtime_error("cannot create DDS publisher/subscriber for node " + name);
  }
  impl_->discovery_id = impl_->context->discoveryInfo()->addNode(impl_->ns, impl_->name);
  detail::NodeImpl* raw = impl_.get();
  impl_->thread = std::thread([raw] { raw->run(); });
}

Node::~Node() = default;

const std::string& Node::name() const { return impl_->name; }
const std::string& Node::fullyQualifiedName() const { return impl_->fq_name; }
const std::string& Node::namespace_() const { return impl_->ns; }
const Logger& Node::logger() const { return impl_->logger; }
Context& Node::context() const { return *impl_->context; }
std::string Node::resolve(const std::string& name) const {
  return remapName(globalRosArgs(), resolveName(name, impl_->name, impl_->ns), impl_->name,
                   impl_->ns);
}

// ------------------------------------------------------------------ generic

namespace {
class SerializedType : public fdds::TopicDataType {
 public:
  explicit SerializedType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 64 * 1024;  // initial payload; PREALLOCATED_WITH_REALLOC grows it
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, frtps::SerializedPayload_t* payload) override {
    auto* v = static_cast<std::vector<uint8_t>*>(data);
    if (v->size() < 4) return false;  // needs the encapsulation header
    if (payload->max_size < v->size()) payload->reserve(static_cast<uint32_t>(v->size()));
    std::memcpy(payload->data, v->data(), v->size());
    payload->length = static_cast<uint32_t>(v->size());
    payload->encapsulation = (*v)[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(frtps::SerializedPayload_t* payload, void* data) override {
    auto* v = static_cast<std::vector<uint8_t>*>(data);
    v->assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return
        [data] { return static_cast<uint32_t>(static_cast<std::vector<uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<uint8_t>*>(data); }
  bool getKey(void*, frtps::InstanceHandle_t*, bool) override { return false; }
};
}  // namespace

fdds::TopicDataType* makeSerializedType(const std::string& dds_type_name) {
  return new SerializedType(dds_type_name);
}

GenericSubscription::GenericSubscription(const Node& node, const std::string& topic,
                                         const std::string& dds_type_name, const Qos& qos,
                                         Callback cb, bool raw_dds_topic)
    : type_(makeSerializedType(dds_type_name)), cb_(std::move(cb)), node_(detail::nodeImpl(node)) {
  const std::string dds_topic = raw_dds_topic ? topic : topicToDds(node.resolve(topic));
  std::function<void()> on_data;
  if (cb_) on_data = [this] { dispatch(); };
  reader_ = std::make_unique<detail::ReaderBase>(node_, dds_topic, type_.get(), qos, true,
                                                 std::move(on_data));
  reader_->enable();
}

GenericSubscription::~GenericSubscription() = default;  // reader_ deleted before being nulled

bool GenericSubscription::take(SerializedMessage& out) {
  return reader_->take(&out.data, &out.info);
}

void GenericSubscription::dispatch() {
  SerializedMessage m;
  while (reader_->take(&m.data, &m.info)) {
    try {
      cb_(m);
    } catch (const std::exception& e) {
      detail::logCallbackError(node_,
                               "generic subscription " + reader_->ddsTopic() + ": " + e.what());
    }
  }
}

int GenericSubscription::matchedPublishers() const { return reader_->matchedWriters(); }
bool GenericSubscription::waitForPublishers(int n, std::chrono::nanoseconds timeout) const {
  return reader_->waitForWriters(n, timeout);
}
const std::string& GenericSubscription::ddsTopic() const { return reader_->ddsTopic(); }

GenericPublisher::GenericPublisher(const Node& node, const std::string& topic,
                                   const std::string& dds_type_name, const Qos& qos,
                                   bool raw_dds_topic)
    : type_(makeSerializedType(dds_type_name)) {
  const std::string dds_topic = raw_dds_topic ? topic : topicToDds(node.resolve(topic));
  writer_ = std::make_unique<detail::WriterBase>(detail::nodeImpl(node), dds_topic, type_.get(),
                                                 qos, true);
}

GenericPublisher::~GenericPublisher() { writer_.reset(); }

bool GenericPublisher::publish(const std::vector<uint8_t>& cdr) {
  return writer_->write(const_cast<std::vector<uint8_t>*>(&cdr));
}
int GenericPublisher::matchedSubscriptions() const { return writer_->matchedReaders(); }
bool GenericPublisher::waitForSubscriptions(int n, std::chrono::nanoseconds timeout) const {
  return writer_->waitForReaders(n, timeout);
}
bool GenericPublisher::waitForAcknowledgments(std::chrono::nanoseconds timeout) const {
  return writer_->waitForAcknowledgments(timeout);
}

}  // namespace pronk::rt
