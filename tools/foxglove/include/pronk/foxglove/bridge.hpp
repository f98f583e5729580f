// DDS side of `pronk foxglove`: every ROS topic the graph discovers (remote writers of rt/...)
// becomes a channel (encoding cdr, schema encoding ros2msg, full definition text). A topic is
// subscribed in DDS (runtime generic subscription, raw CDR) only while a client subscribes to
// it; its payloads go to the server unchanged with the DDS reception timestamp.
//
// Optional: --sim-time (capability "time": /clock drives Time frames and message timestamps) and
// --client-publish (capability "clientPublish": a client channel becomes a runtime
// GenericPublisher of a known pronk type, so the plants' own checks apply to what it sends).
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <string>
#include <utility>

#include "pronk/foxglove/server.hpp"
#include "pronk/services/generic.hpp"
#include "pronk/services/graph.hpp"
#include "pronk/services/node.hpp"

namespace pronk::foxglove {

struct BridgeOptions {
  ServerOptions server;         //!< capabilities / encodings are filled by the bridge
  std::string topics = ".*";    //!< ECMAScript regex, must match the whole ROS topic name
  bool sim_time = false;        //!< capability "time" from /clock
  bool client_publish = false;  //!< capability "clientPublish"
};

struct TopicCounters {
  std::string topic;
  uint32_t channel = 0;
  uint64_t received = 0;  //!< samples taken from DDS while subscribed
  bool subscribed = false;
};

class Bridge {
 public:
  /// Starts the WebSocket server. Throws std::invalid_argument on a bad --topics regex (naming
  /// it) and whatever Server throws.
  Bridge(const services::Node& node, BridgeOptions options);
  ~Bridge();

  /// Reconciles channels with the DDS graph and DDS subscriptions with client subscriptions.
  /// Call periodically (pronk-foxglove: every 20 ms).
  void spinOnce();

  Server& server() { return *server_; }
  std::vector<TopicCounters> counters() const;
  /// Latest /clock time in ns (0 before the first one; only with sim_time).
  uint64_t clockNs() const { return clock_ns_.load(); }

 private:
  struct Topic {
    std::string ros_name, dds_topic, dds_type, ros_type;
    uint32_t channel = 0;
    std::map<std::string, services::Qos> writers;  // by remote guid
    services::Qos subscribed_qos;
    std::shared_ptr<std::atomic<uint64_t>> received = std::make_shared<std::atomic<uint64_t>>(0);
    std::unique_ptr<services::GenericSubscription> sub;
  };
  struct ClientPub {
    std::string topic;
    const void* type = nullptr;  // msgs::TypeInfo*
    std::unique_ptr<services::GenericPublisher> pub;
  };

  void updateGraph();
  void updateSubscriptions();
  void onClock(const std::vector<uint8_t>& cdr);
  std::string clientAdvertise(uint64_t client, const ClientChannel& c);
  std::string clientMessage(uint64_t client, uint32_t channel, const uint8_t* data,
                            std::size_t size);

  const services::Node& node_;
  BridgeOptions options_;
  std::regex topics_;
  uint64_t graph_seen_ = ~uint64_t{0};
  std::map<std::pair<std::string, std::string>, Topic> topics_by_key_;  // (dds topic, dds type)
  std::atomic<uint64_t> clock_ns_{0};
  mutable std::mutex pub_mu_;
  std::map<std::pair<uint64_t, uint32_t>, ClientPub> client_pubs_;
  std::unique_ptr<Server> server_;  // last: stopped first, no callback outlives the maps
};

}  // namespace pronk::foxglove
