#include "pronk/bag/raw_dds.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace pronk::bag {

std::string rosTopicToDds(const std::string& ros_topic) {
  if (ros_topic.empty()) throw std::invalid_argument("empty topic name");
  return "rt" + (ros_topic[0] == '/' ? ros_topic : "/" + ros_topic);
}

std::string ddsTopicToRos(const std::string& dds_topic) {
  return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(2) : std::string();
}

std::string rosTypeToDds(const std::string& ros_type) {
  const auto a = ros_type.find('/');
  const auto b = ros_type.rfind('/');
  if (a == std::string::npos || a == b) return ros_type;
  return ros_type.substr(0, a) + "::" + ros_type.substr(a + 1, b - a - 1) +
         "::dds_::" + ros_type.substr(b + 1) + "_";
}

std::string ddsTypeToRos(const std::string& dds_type) {
  const auto d = dds_type.find("::dds_::");
  if (d == std::string::npos || dds_type.empty() || dds_type.back() != '_') return dds_type;
  const auto ns = dds_type.find("::");  // pkg::msg
  if (ns >= d) return dds_type;
  return dds_type.substr(0, ns) + "/" + dds_type.substr(ns + 2, d - ns - 2) + "/" +
         dds_type.substr(d + 8, dds_type.size() - d - 9);
}

namespace {

struct RawSample {
  std::vector<uint8_t> bytes;
};

// Serialized payload in, serialized payload out.
class RawType : public fdds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 4096;  // initial pool payload size; PREALLOCATED_WITH_REALLOC grows it
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto& b = static_cast<RawSample*>(data)->bytes;
    if (b.size() < 4) return false;
    if (payload->max_size < b.size()) payload->reserve(static_cast<uint32_t>(b.size()));
    std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<uint32_t>(b.size());
    payload->encapsulation = (b[1] & 1) ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    static_cast<RawSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

RmwDuration fromDds(const Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return RmwDuration::infinite();
  return {d.seconds, static_cast<int64_t>(d.nanosec)};
}

Duration_t toDds(const RmwDuration& d) {
  if (d.isInfinite()) return eprosima::fastrtps::c_TimeInfinite;
  return Duration_t(static_cast<int32_t>(d.sec), static_cast<uint32_t>(d.nsec));
}

QosProfile fromWriterQos(const eprosima::fastdds::dds::WriterQos& q) {
  QosProfile p;
  p.history = QosProfile::kHistoryUnknown;
  p.depth = 0;
  p.reliability = q.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS ? QosProfile::kReliable
                                                                         : QosProfile::kBestEffort;
  p.durability = q.m_durability.kind == fdds::VOLATILE_DURABILITY_QOS ? QosProfile::kVolatile
                                                                      : QosProfile::kTransientLocal;
  p.deadline = fromDds(q.m_deadline.period);
  p.lifespan = fromDds(q.m_lifespan.duration);
  p.liveliness = q.m_liveliness.kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS
                     ? QosProfile::kManualByTopic
                     : QosProfile::kAutomatic;
  p.liveliness_lease_duration = fromDds(q.m_liveliness.lease_duration);
  return p;
}

class ParticipantListener : public fdds::DomainParticipantListener {
 public:
  explicit ParticipantListener(RawParticipant::DiscoveryCallback cb) : cb_(std::move(cb)) {}
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (!cb_) return;
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    DiscoveredWriter w;
    w.dds_topic = info.info.topicName().to_string();
    w.dds_type = info.info.typeName().to_string();
    w.qos = fromWriterQos(info.info.m_qos);
    std::ostringstream g;
    g << info.info.guid();
    w.guid = g.str();
    w.alive = info.status != S::REMOVED_WRITER;
    cb_(w);
  }

 private:
  RawParticipant::DiscoveryCallback cb_;
};

class ReaderListener : public fdds::DataReaderListener {
 public:
  explicit ReaderListener(RawParticipant::DataCallback cb) : cb_(std::move(cb)) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) cb_(sample_.bytes.data(), sample_.bytes.size());
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched = s.current_count;
  }
  std::atomic<int> matched{0};

 private:
  RawParticipant::DataCallback cb_;
  RawSample sample_;
};

class WriterListener : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
  std::atomic<int> matched{0};
};

// Same switch and transports as pronk::runtime (services/src/dds.cpp): PRONK_LOCALHOST_ONLY=1
// or ROS_LOCALHOST_ONLY=1 -> UDPv4 whitelisted to 127.0.0.1, no multicast, initial peer
// 127.0.0.1 (participant ids 0..31), plus shared memory.
bool localhostOnlyFromEnv() {
  for (const char* name : {"PRONK_LOCALHOST_ONLY", "ROS_LOCALHOST_ONLY"}) {
    const char* env = std::getenv(name);
    if (env && std::string(env) == "1") return true;
  }
  return false;
}

void applyLocalhostOnly(fdds::DomainParticipantQos& qos) {
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  transport.user_transports.clear();
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = 32;
  transport.user_transports.push_back(udp);
  transport.user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  eprosima::fastrtps::rtps::Locator_t loopback;
  loopback.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loopback, 127, 0, 0, 1);
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(loopback);
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(loopback);
  builtin.avoid_builtin_multicast = true;
}

}  // namespace

struct RawParticipant::Impl {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::unique_ptr<ParticipantListener> listener;
  std::map<std::string, fdds::Topic*> topics;
  std::mutex mutex;

  fdds::Topic* topic(const std::string& name, const std::string& type) {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = topics.find(name); it != topics.end()) {
      if (it->second->get_type_name() != type) {
        throw std::runtime_error("dds: topic '" + name + "' already has type " +
                                 it->second->get_type_name());
      }
      return it->second;
    }
    if (!participant->find_type(type).get()) {
      fdds::TypeSupport ts(new RawType(type));
      if (ts.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("dds: cannot register type " + type);
      }
    }
    fdds::Topic* t = participant->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT);
    if (!t) throw std::runtime_error("dds: cannot create topic " + name);
    topics[name] = t;
    return t;
  }
};

namespace {

class RawReaderImpl : public RawReader {
 public:
  RawReaderImpl(fdds::Subscriber* sub, fdds::DataReader* r, std::unique_ptr<ReaderListener> l)
      : sub_(sub), reader_(r), listener_(std::move(l)) {}
  ~RawReaderImpl() override {
    reader_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
  }
  int matchedPublishers() const override { return listener_->matched.load(); }

 private:
  fdds::Subscriber* sub_;
  fdds::DataReader* reader_;
  std::unique_ptr<ReaderListener> listener_;
};

class RawWriterImpl : public RawWriter {
 public:
  RawWriterImpl(fdds::Publisher* pub, fdds::DataWriter* w, std::unique_ptr<WriterListener> l)
      : pub_(pub), writer_(w), listener_(std::move(l)) {}
  ~RawWriterImpl() override {
    writer_->set_listener(nullptr);
    pub_->delete_datawriter(writer_);
  }
  bool write(const uint8_t* cdr, size_t size) override {
    if (size < 4) return false;
    sample_.bytes.assign(cdr, cdr + size);
    return writer_->write(&sample_);
  }
  int matchedSubscribers() const override { return listener_->matched.load(); }
  bool waitForAcknowledgments(double timeout_s) override {
    const auto sec = static_cast<int32_t>(timeout_s);
    const auto ns = static_cast<uint32_t>((timeout_s - sec) * 1e9);
    return writer_->wait_for_acknowledgments(Duration_t(sec, ns)) == ReturnCode_t::RETCODE_OK;
  }

 private:
  fdds::Publisher* pub_;
  fdds::DataWriter* writer_;
  std::unique_ptr<WriterListener> listener_;
  RawSample sample_;
};

}  // namespace

int RawParticipant::domainIdFromEnv() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 232) {
    throw std::invalid_argument(std::string("ROS_DOMAIN_ID='") + env +
                                "' is not an integer in [0, 232]");
  }
  return static_cast<int>(v);
}

RawParticipant::RawParticipant(const std::string& name, DiscoveryCallback on_writer)
    : impl_(std::make_unique<Impl>()) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pqos;
  factory->get_default_participant_qos(pqos);
  pqos.name(name);
  const std::string enclave = "enclave=/;";
  pqos.user_data().data_vec(
      std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));
  if (localhostOnlyFromEnv()) applyLocalhostOnly(pqos);
  impl_->listener = std::make_unique<ParticipantListener>(std::move(on_writer));
  impl_->participant = factory->create_participant(domainIdFromEnv(), pqos, impl_->listener.get(),
                                                   fdds::StatusMask::none());
  if (!impl_->participant) throw std::runtime_error("dds: cannot create participant");
  impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!impl_->publisher || !impl_->subscriber)
    throw std::runtime_error("dds: cannot create publisher/subscriber");
}

RawParticipant::~RawParticipant() {
  if (!impl_->participant) return;
  impl_->participant->set_listener(nullptr);
  impl_->participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

std::unique_ptr<RawReader> RawParticipant::createReader(const std::string& dds_topic,
                                                        const std::string& dds_type,
                                                        const QosProfile& qos,
                                                        DataCallback on_data) {
  fdds::Topic* t = impl_->topic(dds_topic, dds_type);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = qos.reliability == QosProfile::kBestEffort
                              ? fdds::BEST_EFFORT_RELIABILITY_QOS
                              : fdds::RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = qos.durability == QosProfile::kTransientLocal
                             ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                             : fdds::VOLATILE_DURABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = std::max(qos.depth, 1000);
  rq.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  auto listener = std::make_unique<ReaderListener>(std::move(on_data));
  fdds::DataReader* r =
      impl_->subscriber->create_datareader(t, rq, listener.get(), fdds::StatusMask::all());
  if (!r) throw std::runtime_error("dds: cannot create reader on " + dds_topic);
  return std::make_unique<RawReaderImpl>(impl_->subscriber, r, std::move(listener));
}

std::unique_ptr<RawWriter> RawParticipant::createWriter(const std::string& dds_topic,
                                                        const std::string& dds_type,
                                                        const QosProfile& qos) {
  fdds::Topic* t = impl_->topic(dds_topic, dds_type);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  const bool latched = qos.durability == QosProfile::kTransientLocal;
  wq.reliability().kind = qos.reliability == QosProfile::kBestEffort
                              ? fdds::BEST_EFFORT_RELIABILITY_QOS
                              : fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind =
      latched ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = latched ? std::max(qos.depth, 1) : std::max(qos.depth, 1000);
  if (!qos.deadline.isInfinite()) wq.deadline().period = toDds(qos.deadline);
  if (!qos.lifespan.isInfinite()) wq.lifespan().duration = toDds(qos.lifespan);
  if (!qos.liveliness_lease_duration.isInfinite()) {
    wq.liveliness().lease_duration = toDds(qos.liveliness_lease_duration);
    wq.liveliness().announcement_period =
        toDds(RmwDuration::fromSeconds(qos.liveliness_lease_duration.toSeconds() * 2.0 / 3.0));
  }
  if (qos.liveliness == QosProfile::kManualByTopic)
    wq.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  wq.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  auto listener = std::make_unique<WriterListener>();
  fdds::DataWriter* w =
      impl_->publisher->create_datawriter(t, wq, listener.get(), fdds::StatusMask::all());
  if (!w) throw std::runtime_error("dds: cannot create writer on " + dds_topic);
  return std::make_unique<RawWriterImpl>(impl_->publisher, w, std::move(listener));
}

}  // namespace pronk::bag
