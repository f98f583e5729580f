// Fast DDS backend: ROS 2 environment (domain id, discovery range, localhost-only transports)
// and the counting wrapper of the generated types (malformed payloads).
#include "dds_impl.hpp"

namespace pronk::services {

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

fdds::TopicDataType* newCountingType(fdds::TopicDataType* inner) { return new CountingType(inner); }

uint64_t malformedSamples(const std::string& dds_type_name) {
  std::lock_guard<std::mutex> lock(g_malformed_mutex);
  auto it = malformedCounters().find(dds_type_name);
  return it == malformedCounters().end() ? 0 : it->second->load();
}

}  // namespace pronk::services
