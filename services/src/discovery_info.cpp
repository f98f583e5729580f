// ros_discovery_info (rmw_dds_common/msg/ParticipantEntitiesInfo): CDR by hand, because the Gid
// size is a run-time setting (Humble 24 bytes, Jazzy 16), and the per-participant writer.
#include "pronk/services/discovery_info.hpp"

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "dds_internal.hpp"
#include "pronk/services/generic.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace pronk::services {

std::size_t gidSizeForDistro(const std::string& distro) {
  if (distro == "humble") return kGidSizeHumble;
  if (distro == "iron" || distro == "jazzy" || distro == "kilted" || distro == "rolling")
    return kGidSizeJazzy;
  throw std::invalid_argument("PRONK_ROS_DISTRO: '" + distro +
                              "' is not one of humble, iron, jazzy, kilted, rolling");
}

std::size_t gidSizeFromEnvironment() {
  const char* v = std::getenv("PRONK_ROS_DISTRO");
  return (v == nullptr || *v == '\0') ? kGidSizeJazzy : gidSizeForDistro(v);
}

std::vector<uint8_t> gidFromGuid(const uint8_t (&guid)[16], std::size_t gid_size) {
  if (gid_size < 16) throw std::invalid_argument("gid size must be >= 16");
  std::vector<uint8_t> g(gid_size, 0);
  std::memcpy(g.data(), guid, 16);
  return g;
}

std::string gidToGuidString(const std::vector<uint8_t>& gid) {
  if (gid.size() < 16) return "";
  frtps::GUID_t g;
  std::memcpy(g.guidPrefix.value, gid.data(), 12);
  std::memcpy(g.entityId.value, gid.data() + 12, 4);
  std::ostringstream os;
  os << g;
  return os.str();
}

namespace {
// CDR little endian; alignment is relative to the byte after the encapsulation header.
class CdrOut {
 public:
  CdrOut() : b_{0x00, 0x01, 0x00, 0x00} {}
  void align4() {
    while ((b_.size() - 4) % 4 != 0) b_.push_back(0);
  }
  void u32(uint32_t v) {
    align4();
    for (int i = 0; i < 4; ++i) b_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void bytes(const std::vector<uint8_t>& v) { b_.insert(b_.end(), v.begin(), v.end()); }
  void str(const std::string& s) {
    u32(static_cast<uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  std::vector<uint8_t> take() { return std::move(b_); }

 private:
  std::vector<uint8_t> b_;
};

class CdrIn {
 public:
  explicit CdrIn(const std::vector<uint8_t>& b) : b_(b) {}
  bool header() {
    if (b_.size() < 4 || b_[0] != 0x00 || (b_[1] != 0x01 && b_[1] != 0x00)) return false;
    little_ = b_[1] == 0x01;
    pos_ = 4;
    return true;
  }
  bool u32(uint32_t& v) {
    while ((pos_ - 4) % 4 != 0) ++pos_;
    if (pos_ + 4 > b_.size()) return false;
    v = 0;
    for (int i = 0; i < 4; ++i) {
      const uint32_t byte = b_[pos_ + static_cast<std::size_t>(little_ ? i : 3 - i)];
      v |= byte << (8 * i);
    }
    pos_ += 4;
    return true;
  }
  bool bytes(std::size_t n, std::vector<uint8_t>& out) {
    if (pos_ + n > b_.size()) return false;
    out.assign(b_.begin() + static_cast<std::ptrdiff_t>(pos_),
               b_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
    pos_ += n;
    return true;
  }
  bool str(std::string& s, std::size_t bound) {
    uint32_t n = 0;
    if (!u32(n) || n == 0 || n - 1 > bound || pos_ + n > b_.size() || b_[pos_ + n - 1] != 0)
      return false;
    s.assign(reinterpret_cast<const char*>(b_.data() + pos_), n - 1);
    if (s.find('\0') != std::string::npos) return false;
    pos_ += n;
    return true;
  }
  // Only CDR padding (< 4 bytes) may follow the message.
  bool atEnd() const { return b_.size() >= pos_ && b_.size() - pos_ < 4; }
  std::size_t remaining() const { return b_.size() - pos_; }

 private:
  const std::vector<uint8_t>& b_;
  std::size_t pos_ = 0;
  bool little_ = true;
};
}  // namespace

std::vector<uint8_t> encodeParticipantEntities(const ParticipantEntities& info,
                                               std::size_t gid_size) {
  auto check = [&](const std::vector<uint8_t>& g) {
    if (g.size() != gid_size)
      throw std::invalid_argument("gid of " + std::to_string(g.size()) + " bytes, expected " +
                                  std::to_string(gid_size));
  };
  CdrOut o;
  check(info.gid);
  o.bytes(info.gid);
  o.u32(static_cast<uint32_t>(info.nodes.size()));
  for (const NodeEntities& n : info.nodes) {
    if (n.node_namespace.size() > 256 || n.node_name.size() > 256)
      throw std::invalid_argument("node namespace / name longer than 256 characters");
    o.str(n.node_namespace);
    o.str(n.node_name);
    for (const auto* seq : {&n.reader_gids, &n.writer_gids}) {
      o.u32(static_cast<uint32_t>(seq->size()));
      for (const auto& g : *seq) {
        check(g);
        o.bytes(g);
      }
    }
  }
  return o.take();
}

std::optional<ParticipantEntities> decodeParticipantEntities(const std::vector<uint8_t>& cdr,
                                                             std::size_t gid_size) {
  CdrIn in(cdr);
  ParticipantEntities info;
  uint32_t n_nodes = 0;
  if (!in.header() || !in.bytes(gid_size, info.gid) || !in.u32(n_nodes)) return std::nullopt;
  // Each node needs at least 4 u32s: reject absurd counts before allocating.
  if (n_nodes > in.remaining() / 16) return std::nullopt;
  info.nodes.resize(n_nodes);
  for (NodeEntities& n : info.nodes) {
    if (!in.str(n.node_namespace, 256) || !in.str(n.node_name, 256)) return std::nullopt;
    for (auto* seq : {&n.reader_gids, &n.writer_gids}) {
      uint32_t count = 0;
      if (!in.u32(count) || count > in.remaining() / gid_size) return std::nullopt;
      seq->resize(count);
      for (auto& g : *seq)
        if (!in.bytes(gid_size, g)) return std::nullopt;
    }
  }
  if (!in.atEnd()) return std::nullopt;
  return info;
}

std::optional<ParticipantEntities> decodeParticipantEntitiesAnyGid(const std::vector<uint8_t>& cdr,
                                                                   std::size_t* gid_size) {
  for (std::size_t size : {kGidSizeJazzy, kGidSizeHumble}) {
    if (auto info = decodeParticipantEntities(cdr, size)) {
      if (gid_size != nullptr) *gid_size = size;
      return info;
    }
  }
  return std::nullopt;
}

namespace detail {

DiscoveryInfoWriter::DiscoveryInfoWriter(fdds::DomainParticipant* participant, std::size_t gid_size)
    : participant_(participant), gid_size_(gid_size), registry_(registryFor(participant)) {
  if (gid_size_ != kGidSizeJazzy && gid_size_ != kGidSizeHumble)
    throw std::invalid_argument("ros_discovery_info gid size must be 16 (Iron+) or 24 (Humble)");
  const frtps::GUID_t g = participant_->guid();
  std::memcpy(participant_guid_.data(), g.guidPrefix.value, 12);
  std::memcpy(participant_guid_.data() + 12, g.entityId.value, 4);
  // Serialized type: the registry entry is "generic", so a GenericSubscription on
  // ros_discovery_info in the same process (pronk topic echo, pronk node list) shares it.
  fdds::TopicDataType* type = makeSerializedType(kDiscoveryInfoType);
  topic_ = acquireTopicIn(*registry_, participant_, kDiscoveryInfoTopic, type, true);
  delete type;  // the registry registered its own copy
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) {
    releaseTopicIn(*registry_, participant_, topic_);
    throw std::runtime_error("cannot create the ros_discovery_info publisher");
  }
  // rmw_fastrtps (init_rmw_context_impl.cpp): reliable, transient local, keep last 1.
  fdds::DataWriterQos q = publisher_->get_default_datawriter_qos();
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.endpoint().history_memory_policy = frtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  writer_ = publisher_->create_datawriter(topic_, q);
  if (writer_ == nullptr) {
    participant_->delete_publisher(publisher_);
    releaseTopicIn(*registry_, participant_, topic_);
    throw std::runtime_error("cannot create the ros_discovery_info writer");
  }
}

DiscoveryInfoWriter::~DiscoveryInfoWriter() {
  publisher_->delete_datawriter(writer_);
  participant_->delete_publisher(publisher_);
  releaseTopicIn(*registry_, participant_, topic_);
}

uint64_t DiscoveryInfoWriter::addNode(const std::string& ns, const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const uint64_t id = next_id_++;
  nodes_[id] = NodeEntry{ns, name, {}, {}};
  publishLocked();
  return id;
}

void DiscoveryInfoWriter::removeNode(uint64_t node) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (nodes_.erase(node) > 0) publishLocked();
}

void DiscoveryInfoWriter::addEndpoint(uint64_t node, const std::array<uint8_t, 16>& guid,
                                      bool is_writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = nodes_.find(node);
  if (it == nodes_.end()) return;
  (is_writer ? it->second.writers : it->second.readers).push_back(guid);
  publishLocked();
}

void DiscoveryInfoWriter::removeEndpoint(uint64_t node, const std::array<uint8_t, 16>& guid,
                                         bool is_writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = nodes_.find(node);
  if (it == nodes_.end()) return;
  auto& v = is_writer ? it->second.writers : it->second.readers;
  auto e = std::find(v.begin(), v.end(), guid);
  if (e == v.end()) return;
  v.erase(e);
  publishLocked();
}

void DiscoveryInfoWriter::publishLocked() {
  auto gid = [&](const std::array<uint8_t, 16>& g) {
    std::vector<uint8_t> out(gid_size_, 0);
    std::memcpy(out.data(), g.data(), 16);
    return out;
  };
  ParticipantEntities info;
  info.gid = gid(participant_guid_);
  for (const auto& [id, n] : nodes_) {
    NodeEntities e;
    e.node_namespace = n.ns;
    e.node_name = n.name;
    for (const auto& r : n.readers) e.reader_gids.push_back(gid(r));
    for (const auto& w : n.writers) e.writer_gids.push_back(gid(w));
    info.nodes.push_back(std::move(e));
  }
  std::vector<uint8_t> cdr = encodeParticipantEntities(info, gid_size_);
  writer_->write(&cdr);  // keep last 1: a lost update is superseded by the next
}

}  // namespace detail
}  // namespace pronk::services
