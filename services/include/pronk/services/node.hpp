// Node, typed Publisher / Subscription, Service / Client: a thin rclcpp-like layer over Fast DDS.
//
//   pronk::services::Node node("sim");
//   auto pub = node.createPublisher<pronk_msgs::msg::JointState>("/pronk/joint_states",
//                                                              pronk::services::Qos::SensorData());
//   auto sub = node.createSubscription<pronk_msgs::msg::JointCommand>(
//       "/pronk/joint_command", pronk::services::Qos::Default(),
//       [](const pronk_msgs::msg::JointCommand& cmd) { ... });
//
// Threading: callbacks (subscriptions, service handlers) of one Node run one at a time on that
// node's executor thread, started by the constructor (or, with NodeOptions::dispatch =
// Dispatch::kInline, on Fast DDS's receive thread when the node is idle). publish() and
// Client::call() are thread-safe and may be called from any thread, including from callbacks.
// Entities keep the node's DDS objects alive; destroy them before the Node when possible.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pronk/msgs/traits.hpp"
#include "pronk/services/context.hpp"
#include "pronk/services/log.hpp"
#include "pronk/services/qos.hpp"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace pronk::services {

class Node;

/// Where a node's subscription and service callbacks run (docs/runtime.md, "Latency").
enum class Dispatch {
  /// On the node's executor thread: Fast DDS's receive thread wakes it (one extra thread
  /// wake-up, tens of microseconds on a loaded VM, per sample).
  kExecutor,
  /// Directly on Fast DDS's receive thread when the node runs no other callback (else as
  /// kExecutor). Still one callback of the node at a time. Callbacks must not block: while one
  /// runs, no other sample of the process's participant is received on that transport, and a
  /// Client::call() from such a callback would wait for a reply that thread has to deliver. Nor
  /// may such a callback destroy a subscription of its node (Fast DDS forbids deleting a reader
  /// from its listener).
  kInline,
};

struct NodeOptions {
  std::string namespace_ = "/";  //!< node namespace, e.g. "/robot1"
  ContextOptions context;        //!< used only if this node creates the process context
  Dispatch dispatch = Dispatch::kExecutor;
};

/// Metadata of a received sample.
struct MessageInfo {
  int64_t source_timestamp_ns = 0;     //!< writer clock (CLOCK_REALTIME) at write
  int64_t reception_timestamp_ns = 0;  //!< reader clock at reception
};

/// 16-byte GUID + sequence number: identifies a service request (rmw_request_id_t equivalent).
struct SampleId {
  std::array<uint8_t, 16> guid{};
  int64_t sequence_number = 0;
};

namespace detail {
struct NodeImpl;

class WriterBase {
 public:
  WriterBase(std::shared_ptr<NodeImpl> node, const std::string& dds_topic,
             eprosima::fastdds::dds::TopicDataType* type, const Qos& qos, bool generic);
  ~WriterBase();
  /// Writes a sample; `related` (may be null) goes into WriteParams::related_sample_identity,
  /// `assigned` (may be null) receives the identity Fast DDS assigned to the sample.
  bool write(void* sample, const SampleId* related = nullptr, SampleId* assigned = nullptr);
  int matchedReaders() const;
  bool waitForReaders(int n, std::chrono::nanoseconds timeout) const;
  /// Blocks until every matched reliable reader acknowledged every sample written (or timeout).
  bool waitForAcknowledgments(std::chrono::nanoseconds timeout) const;
  /// True when the reader with this GUID (16 bytes) is matched.
  bool isMatched(const std::array<uint8_t, 16>& reader_guid) const;
  std::array<uint8_t, 16> guid() const;
  const std::string& ddsTopic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class ReaderBase {
 public:
  /// `on_data` runs on the node's executor thread whenever samples may be available (may be empty).
  ReaderBase(std::shared_ptr<NodeImpl> node, const std::string& dds_topic,
             eprosima::fastdds::dds::TopicDataType* type, const Qos& qos, bool generic,
             std::function<void()> on_data, bool on_listener_thread = false);
  ~ReaderBase();
  /// Starts dispatching to `on_data` (call once the owner is fully constructed).
  void enable();
  /// Stops dispatching; waits for a listener-thread callback in progress.
  void disable();
  /// Takes the next valid sample into `sample`; false if none.
  bool take(void* sample, MessageInfo* info = nullptr, SampleId* id = nullptr,
            SampleId* related = nullptr);
  int matchedWriters() const;
  bool waitForWriters(int n, std::chrono::nanoseconds timeout) const;
  /// Blocks until unread data is available (polling use without callback).
  bool waitForData(std::chrono::nanoseconds timeout);
  std::array<uint8_t, 16> guid() const;
  const std::string& ddsTopic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::shared_ptr<NodeImpl> nodeImpl(const Node& node);
std::string resolveTopic(const Node& node, const std::string& name);
void logCallbackError(const std::shared_ptr<NodeImpl>& node, const std::string& what);
}  // namespace detail

template <typename T>
class Publisher {
 public:
  Publisher(const Node& node, const std::string& topic, const Qos& qos);
  /// Publishes; returns false when the middleware rejects the sample.
  bool publish(const T& msg) { return writer_.write(const_cast<T*>(&msg)); }
  int matchedSubscriptions() const { return writer_.matchedReaders(); }
  bool waitForSubscriptions(int n, std::chrono::nanoseconds timeout) const {
    return writer_.waitForReaders(n, timeout);
  }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  typename msgs::MsgTraits<T>::PubSubType type_;
  detail::WriterBase writer_;
};

template <typename T>
class Subscription {
 public:
  using Callback = std::function<void(const T&, const MessageInfo&)>;
  /// With an empty callback the subscription is polled with take().
  Subscription(const Node& node, const std::string& topic, const Qos& qos, Callback cb);
  bool take(T& out, MessageInfo* info = nullptr) { return reader_->take(&out, info); }
  bool waitForData(std::chrono::nanoseconds timeout) { return reader_->waitForData(timeout); }
  int matchedPublishers() const { return reader_->matchedWriters(); }
  bool waitForPublishers(int n, std::chrono::nanoseconds timeout) const {
    return reader_->waitForWriters(n, timeout);
  }
  const std::string& topic() const { return topic_; }

 private:
  void dispatch();
  std::string topic_;
  typename msgs::MsgTraits<T>::PubSubType type_;
  Callback cb_;
  std::shared_ptr<detail::NodeImpl> node_;
  std::unique_ptr<detail::ReaderBase> reader_;
};

/// Service server on rq/<name>Request / rr/<name>Reply (rmw_fastrtps_cpp convention).
/// Srv is a tag from "pronk/msgs/all.hpp", e.g. pronk::srv::Episode.
template <typename Srv>
class Service {
 public:
  using Request = typename Srv::Request;
  using Response = typename Srv::Response;
  /// Handler runs on the node's executor; it fills `response`. If it throws, the error is
  /// logged and no reply is sent (the client times out).
  using Handler = std::function<void(const Request& request, Response& response)>;
  Service(const Node& node, const std::string& name, Handler handler);
  const std::string& name() const { return name_; }

 private:
  void dispatch();
  std::string name_;
  typename msgs::MsgTraits<Request>::PubSubType req_type_;
  typename msgs::MsgTraits<Response>::PubSubType res_type_;
  Handler handler_;
  std::shared_ptr<detail::NodeImpl> node_;
  std::unique_ptr<detail::WriterBase> writer_;
  std::unique_ptr<detail::ReaderBase> reader_;
};

namespace detail {
/// Type-erased client core (pending request table, reply matching by related_sample_identity).
class ClientCore {
 public:
  ClientCore(std::shared_ptr<NodeImpl> node, const std::string& fq_name,
             eprosima::fastdds::dds::TopicDataType* req_type,
             eprosima::fastdds::dds::TopicDataType* res_type, std::function<void*()> make_res,
             std::function<void(void*)> free_res);
  ~ClientCore();
  bool waitForService(std::chrono::nanoseconds timeout) const;
  /// Sends and waits; on success the reply sample is moved into *out (a Response*).
  /// A non-empty `abort` is polled while waiting: true gives up early (returns false).
  bool call(void* request, void* out, std::function<void(void*, void*)> move_into,
            std::chrono::nanoseconds timeout, const std::function<bool()>& abort = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace detail

template <typename Srv>
class Client {
 public:
  using Request = typename Srv::Request;
  using Response = typename Srv::Response;
  Client(const Node& node, const std::string& name);
  /// True once the server's request reader and reply writer are both matched.
  bool waitForService(std::chrono::nanoseconds timeout) const {
    return core_->waitForService(timeout);
  }
  /// Synchronous call: waits for the service (within `timeout`), sends, waits for the reply.
  /// Returns std::nullopt on timeout. Thread-safe; concurrent calls are matched by request id.
  std::optional<Response> call(const Request& request, std::chrono::nanoseconds timeout);
  /// As call(), but gives up (std::nullopt) as soon as `abort()` returns true (polled every
  /// 20 ms), e.g. when the server left the graph.
  std::optional<Response> call(const Request& request, std::chrono::nanoseconds timeout,
                               const std::function<bool()>& abort);
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  typename msgs::MsgTraits<Request>::PubSubType req_type_;
  typename msgs::MsgTraits<Response>::PubSubType res_type_;
  std::unique_ptr<detail::ClientCore> core_;
};

class Node {
 public:
  /// Creates (or joins) the process context and starts the executor thread.
  /// Throws std::invalid_argument on an invalid node name / namespace / ROS_DOMAIN_ID.
  explicit Node(const std::string& name, const NodeOptions& options = {});
  virtual ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const;                //!< "sim"
  const std::string& fullyQualifiedName() const;  //!< "/sim" or "/ns/sim"
  const std::string& namespace_() const;
  const Logger& logger() const;
  Context& context() const;

  /// Resolves a topic/service name against this node (see names.hpp).
  std::string resolve(const std::string& name) const;

  template <typename T>
  std::shared_ptr<Publisher<T>> createPublisher(const std::string& topic, const Qos& qos) const {
    return std::make_shared<Publisher<T>>(*this, topic, qos);
  }
  template <typename T>
  std::shared_ptr<Subscription<T>> createSubscription(const std::string& topic, const Qos& qos,
                                                      std::function<void(const T&)> cb) const {
    typename Subscription<T>::Callback wrapped;
    if (cb) wrapped = [cb = std::move(cb)](const T& m, const MessageInfo&) { cb(m); };
    return std::make_shared<Subscription<T>>(*this, topic, qos, std::move(wrapped));
  }
  template <typename T>
  std::shared_ptr<Subscription<T>> createSubscriptionWithInfo(
      const std::string& topic, const Qos& qos, typename Subscription<T>::Callback cb) const {
    return std::make_shared<Subscription<T>>(*this, topic, qos, std::move(cb));
  }
  template <typename Srv>
  std::shared_ptr<Service<Srv>> createService(const std::string& name,
                                              typename Service<Srv>::Handler handler) const {
    return std::make_shared<Service<Srv>>(*this, name, std::move(handler));
  }
  template <typename Srv>
  std::shared_ptr<Client<Srv>> createClient(const std::string& name) const {
    return std::make_shared<Client<Srv>>(*this, name);
  }

 private:
  friend std::shared_ptr<detail::NodeImpl> detail::nodeImpl(const Node& node);
  std::shared_ptr<detail::NodeImpl> impl_;
};

// ---------------------------------------------------------------- template bodies

template <typename T>
Publisher<T>::Publisher(const Node& node, const std::string& topic, const Qos& qos)
    : topic_(node.resolve(topic)),
      writer_(detail::nodeImpl(node), "rt" + topic_, &type_, qos, false) {}

template <typename T>
Subscription<T>::Subscription(const Node& node, const std::string& topic, const Qos& qos,
                              Callback cb)
    : topic_(node.resolve(topic)), cb_(std::move(cb)), node_(detail::nodeImpl(node)) {
  std::function<void()> on_data;
  if (cb_) on_data = [this] { dispatch(); };
  reader_ = std::make_unique<detail::ReaderBase>(node_, "rt" + topic_, &type_, qos, false,
                                                 std::move(on_data));
  reader_->enable();
}

template <typename T>
void Subscription<T>::dispatch() {
  T msg;
  MessageInfo info;
  while (reader_->take(&msg, &info)) {
    try {
      cb_(msg, info);
    } catch (const std::exception& e) {
      detail::logCallbackError(node_, "subscription " + topic_ + ": " + e.what());
    }
  }
}

template <typename Srv>
Service<Srv>::Service(const Node& node, const std::string& name, Handler handler)
    : name_(node.resolve(name)), handler_(std::move(handler)), node_(detail::nodeImpl(node)) {
  writer_ = std::make_unique<detail::WriterBase>(node_, "rr" + name_ + "Reply", &res_type_,
                                                 Qos::Services(), false);
  reader_ = std::make_unique<detail::ReaderBase>(node_, "rq" + name_ + "Request", &req_type_,
                                                 Qos::Services(), false, [this] { dispatch(); });
  reader_->enable();
}

template <typename Srv>
void Service<Srv>::dispatch() {
  Request req;
  SampleId id, related;
  while (reader_->take(&req, nullptr, &id, &related)) {
    Response res;
    try {
      handler_(req, res);
    } catch (const std::exception& e) {
      detail::logCallbackError(node_, "service " + name_ + ": " + e.what());
      continue;
    }
    // rmw_fastrtps: the client announces its reply reader in related_sample_identity.writer_guid;
    // wait (bounded) until that reader is matched so the volatile reply is not lost.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!writer_->isMatched(related.guid) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!writer_->isMatched(related.guid)) {
      detail::logCallbackError(
          node_, "service " + name_ + ": client reply reader not matched, replying anyway");
    }
    writer_->write(&res, &id, nullptr);
  }
}

template <typename Srv>
Client<Srv>::Client(const Node& node, const std::string& name) : name_(node.resolve(name)) {
  core_ = std::make_unique<detail::ClientCore>(
      detail::nodeImpl(node), name_, &req_type_, &res_type_,
      [] { return static_cast<void*>(new Response()); },
      [](void* p) { delete static_cast<Response*>(p); });
}

template <typename Srv>
std::optional<typename Client<Srv>::Response> Client<Srv>::call(const Request& request,
                                                                std::chrono::nanoseconds timeout) {
  return call(request, timeout, {});
}

template <typename Srv>
std::optional<typename Client<Srv>::Response> Client<Srv>::call(
    const Request& request, std::chrono::nanoseconds timeout, const std::function<bool()>& abort) {
  Response out;
  const bool ok = core_->call(
      const_cast<Request*>(&request), &out,
      [](void* dst, void* src) {
        *static_cast<Response*>(dst) = std::move(*static_cast<Response*>(src));
      },
      timeout, abort);
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace pronk::services
