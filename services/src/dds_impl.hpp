// Internals of the Fast DDS backend (dds_*.cpp) shared between its files: the Fast DDS includes,
// GUID / duration / QoS conversions, the per-participant topic registry and a node's executor
// (NodeImpl). Not installed; only the runtime's sources include it.
#pragma once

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
#include "pronk/services/discovery_info.hpp"
#include "pronk/services/discovery_range.hpp"
#include "pronk/services/generic.hpp"
#include "pronk/services/graph.hpp"
#include "pronk/services/malformed.hpp"
#include "pronk/services/names.hpp"
#include "pronk/services/node.hpp"
#include "pronk/services/ros_args.hpp"
#include "pronk/services/security.hpp"

#include "dds_internal.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace pronk::services {

// ---- environment (dds_environment.cpp)
/// Transports and discovery restricted to 127.0.0.1 (ROS_LOCALHOST_ONLY / LOCALHOST range).
void applyLocalhostOnly(fdds::DomainParticipantQos& qos, bool shared_memory);
/// The generated type `inner` wrapped so that undecodable payloads are counted (takes ownership).
fdds::TopicDataType* newCountingType(fdds::TopicDataType* inner);
// ---- generic (dds_generic.cpp)
fdds::TopicDataType* makeSerializedType(const std::string& dds_type_name);

// ---- GUID, duration and QoS conversions
inline std::string guidToString(const frtps::GUID_t& g) {
  std::ostringstream os;
  os << g;
  return os.str();
}

inline std::array<uint8_t, 16> guidBytes(const frtps::GUID_t& g) {
  std::array<uint8_t, 16> out{};
  std::memcpy(out.data(), g.guidPrefix.value, 12);
  std::memcpy(out.data() + 12, g.entityId.value, 4);
  return out;
}

inline frtps::GUID_t guidFromBytes(const std::array<uint8_t, 16>& b) {
  frtps::GUID_t g;
  std::memcpy(g.guidPrefix.value, b.data(), 12);
  std::memcpy(g.entityId.value, b.data() + 12, 4);
  return g;
}

inline SampleId toSampleId(const frtps::SampleIdentity& s) {
  SampleId id;
  id.guid = guidBytes(s.writer_guid());
  id.sequence_number = s.sequence_number().to64long();
  return id;
}

inline frtps::SampleIdentity fromSampleId(const SampleId& id) {
  frtps::SampleIdentity s;
  s.writer_guid(guidFromBytes(id.guid));
  frtps::SequenceNumber_t sn;
  sn.high = static_cast<int32_t>(id.sequence_number >> 32);
  sn.low = static_cast<uint32_t>(id.sequence_number & 0xffffffffu);
  s.sequence_number(sn);
  return s;
}

inline std::chrono::nanoseconds fromDuration(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return kInfiniteDuration;
  return std::chrono::seconds(d.seconds) + std::chrono::nanoseconds(d.nanosec);
}

inline eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds d) {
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

// ---- writer / reader QoS (dds_node.cpp)
fdds::DataWriterQos writerQos(const Qos& q, const fdds::DataWriterQos& xml);
fdds::DataReaderQos readerQos(const Qos& q, const fdds::DataReaderQos& xml);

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

}  // namespace detail

}  // namespace pronk::services
