#include "pronk/foxglove/bridge.hpp"

#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "pronk/foxglove/schema.hpp"
#include "pronk/msgs/type_registry.hpp"
#include "pronk/services/names.hpp"
#include "pronk/services/time.hpp"

namespace pronk::foxglove {

namespace {

// As the recorder (rosbag2's adaptive QoS): reliable only if every publisher is reliable,
// transient local only if every publisher is transient local (then the latched sample arrives).
services::Qos adapt(const std::map<std::string, services::Qos>& writers) {
  services::Qos q = services::Qos().keepLast(100).reliable().transientLocal();
  for (const auto& [g, w] : writers) {
    if (w.reliability == services::Reliability::kBestEffort) q.bestEffort();
    if (w.durability != services::Durability::kTransientLocal)
      q.durability = services::Durability::kVolatile;
  }
  return q;
}

// builtin_interfaces/Time at the start of a CDR payload (Clock has only that member).
bool readStamp(const std::vector<uint8_t>& cdr, uint64_t& ns) {
  if (cdr.size() < 12) return false;
  const bool le = cdr[1] & 1;  // encapsulation 00 01 = CDR_LE, 00 00 = CDR_BE
  auto u32 = [&](std::size_t o) {
    return le ? uint32_t(cdr[o]) | uint32_t(cdr[o + 1]) << 8 | uint32_t(cdr[o + 2]) << 16 |
                    uint32_t(cdr[o + 3]) << 24
              : uint32_t(cdr[o + 3]) | uint32_t(cdr[o + 2]) << 8 | uint32_t(cdr[o + 1]) << 16 |
                    uint32_t(cdr[o]) << 24;
  };
  const int32_t sec = static_cast<int32_t>(u32(4));
  const uint32_t nsec = u32(8);
  if (sec < 0 || nsec >= 1000000000u) return false;
  ns = static_cast<uint64_t>(sec) * 1000000000ull + nsec;
  return true;
}

}  // namespace

Bridge::Bridge(const services::Node& node, BridgeOptions options)
    : node_(node), options_(std::move(options)) {
  try {
    topics_ = std::regex(options_.topics, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument("--topics: invalid regular expression '" + options_.topics +
                                "': " + e.what());
  }
  ServerOptions so = options_.server;
  so.capabilities.clear();
  so.supported_encodings.clear();
  if (options_.sim_time) so.capabilities.push_back("time");
  if (options_.client_publish) {
    so.capabilities.push_back("clientPublish");
    so.supported_encodings.push_back("cdr");
  }
  so.metadata["pronk_topics_regex"] = options_.topics;
  ServerCallbacks cb;
  if (options_.client_publish) {
    cb.client_advertise = [this](uint64_t c, const ClientChannel& ch) {
      return clientAdvertise(c, ch);
    };
    cb.client_unadvertise = [this](uint64_t c, uint32_t id) {
      std::lock_guard<std::mutex> lock(pub_mu_);
      client_pubs_.erase({c, id});
    };
    cb.client_message = [this](uint64_t c, uint32_t id, const uint8_t* d, std::size_t n) {
      return clientMessage(c, id, d, n);
    };
    cb.client_closed = [this](uint64_t c) {
      std::lock_guard<std::mutex> lock(pub_mu_);
      for (auto it = client_pubs_.begin(); it != client_pubs_.end();)
        it = it->first.first == c ? client_pubs_.erase(it) : std::next(it);
    };
  }
  server_ = std::make_unique<Server>(std::move(so), std::move(cb));
}

Bridge::~Bridge() {
  for (auto& [k, t] : topics_by_key_) t.sub.reset();  // no DDS callback reaches the server now
  server_.reset();
}

void Bridge::spinOnce() {
  updateGraph();
  updateSubscriptions();
}

void Bridge::updateGraph() {
  services::GraphCache& graph = node_.context().graph();
  const uint64_t v = graph.version();
  if (v == graph_seen_) return;
  graph_seen_ = v;
  std::map<std::pair<std::string, std::string>, std::map<std::string, services::Qos>> current;
  for (const services::EndpointInfo& e : graph.endpoints()) {
    if (!e.is_writer || services::ddsTopicKind(e.dds_topic) != 't') continue;
    const std::string ros_name = services::ddsToRosName(e.dds_topic);
    // With --sim-time /clock is always taken (it drives the Time frames), whatever --topics says.
    const bool clock = options_.sim_time && ros_name == "/clock";
    if (ros_name.empty() || (!clock && !std::regex_match(ros_name, topics_))) continue;
    current[{e.dds_topic, e.dds_type}][e.guid] = e.qos;
  }
  // New channels (one per topic and type, as foxglove_bridge).
  for (auto& [key, writers] : current) {
    auto it = topics_by_key_.find(key);
    if (it == topics_by_key_.end()) {
      Topic t;
      t.dds_topic = key.first;
      t.dds_type = key.second;
      t.ros_name = services::ddsToRosName(key.first);
      const Schema s = schemaFor(key.second);
      t.ros_type = s.name;
      Channel ch;
      ch.topic = t.ros_name;
      ch.encoding = "cdr";
      ch.schema_name = s.name;
      ch.schema = s.text;
      ch.schema_encoding = s.encoding.empty() ? "ros2msg" : s.encoding;
      t.channel = server_->addChannel(ch);
      if (s.text.empty()) {
        const std::string line = "no definition for " + s.name + " (" + t.ros_name +
                                 "): advertised with an empty schema";
        if (options_.server.log)
          options_.server.log(line);
        else
          std::cerr << "pronk foxglove: " << line << "\n";
      }
      it = topics_by_key_.emplace(key, std::move(t)).first;
    }
    it->second.writers = writers;
  }
  // Topics without publishers are unadvertised (clients resubscribe when they come back).
  for (auto it = topics_by_key_.begin(); it != topics_by_key_.end();) {
    if (!current.count(it->first)) {
      it->second.sub.reset();
      server_->removeChannel(it->second.channel);
      it = topics_by_key_.erase(it);
    } else {
      ++it;
    }
  }
}

void Bridge::updateSubscriptions() {
  for (auto& [key, t] : topics_by_key_) {
    const bool is_clock = options_.sim_time && t.ros_name == "/clock";
    const bool want = is_clock || server_->hasSubscribers(t.channel);
    if (!want) {
      t.sub.reset();
      continue;
    }
    const services::Qos q = adapt(t.writers);
    if (t.sub && q.reliability == t.subscribed_qos.reliability &&
        q.durability == t.subscribed_qos.durability) {
      continue;
    }
    t.sub.reset();
    t.subscribed_qos = q;
    Server* server = server_.get();
    const uint32_t channel = t.channel;
    auto received = t.received;
    const bool sim_time = options_.sim_time;
    t.sub = std::make_unique<services::GenericSubscription>(
        node_, t.dds_topic, t.dds_type, q,
        [this, server, channel, received, sim_time,
         is_clock](const services::SerializedMessage& m) {
          ++*received;
          if (is_clock) onClock(m.data);
          uint64_t ts = m.info.reception_timestamp_ns > 0
                            ? static_cast<uint64_t>(m.info.reception_timestamp_ns)
                            : static_cast<uint64_t>(services::nowNs());
          // Sim time: the same clock as the Time frames (0 before the first /clock, as rclcpp).
          if (sim_time) ts = clock_ns_.load();
          server->publish(channel, ts, std::make_shared<const std::vector<uint8_t>>(m.data));
        },
        /*raw_dds_topic=*/true);
  }
}

void Bridge::onClock(const std::vector<uint8_t>& cdr) {
  uint64_t ns = 0;
  if (!readStamp(cdr, ns)) return;
  clock_ns_ = ns;
  server_->broadcastTime(ns);
}

std::vector<TopicCounters> Bridge::counters() const {
  std::vector<TopicCounters> out;
  for (const auto& [k, t] : topics_by_key_)
    out.push_back({t.ros_name, t.channel, t.received->load(), t.sub != nullptr});
  return out;
}

std::string Bridge::clientAdvertise(uint64_t client, const ClientChannel& c) {
  if (c.encoding != "cdr") return "encoding '" + c.encoding + "' not supported (only cdr)";
  const std::string why = services::validateFullName(c.topic);
  if (!why.empty()) return "topic '" + c.topic + "': " + why;
  std::string type = c.schema_name;
  // Foxglove may send "pkg/Name"; the registry knows "pkg/msg/Name".
  if (type.find("/msg/") == std::string::npos) {
    const auto slash = type.find('/');
    if (slash != std::string::npos) type = type.substr(0, slash) + "/msg" + type.substr(slash);
  }
  const msgs::TypeInfo* info = msgs::findType(type);
  if (!info || info->ros_name.find("/msg/") == std::string::npos)
    return "schemaName '" + c.schema_name + "' is not a pronk message type";
  // Offer latched QoS when a subscriber of the topic asks for it (estop, feedforward), the
  // default (reliable, volatile) otherwise.
  services::Qos qos = services::Qos::Default();
  const std::string dds_topic = services::topicToDds(c.topic);
  for (const services::EndpointInfo& e : node_.context().graph().endpoints()) {
    if (e.is_writer || e.dds_topic != dds_topic) continue;
    if (e.dds_type != info->dds_name)
      return "topic " + c.topic + " has subscribers of type " + e.ros_type + ", not " +
             info->ros_name;
    if (e.qos.durability == services::Durability::kTransientLocal) qos = services::Qos::Latched();
  }
  ClientPub p;
  p.topic = c.topic;
  p.type = info;
  p.pub = std::make_unique<services::GenericPublisher>(node_, dds_topic, info->dds_name, qos,
                                                       /*raw_dds_topic=*/true);
  std::lock_guard<std::mutex> lock(pub_mu_);
  client_pubs_[{client, c.id}] = std::move(p);
  return "";
}

std::string Bridge::clientMessage(uint64_t client, uint32_t channel, const uint8_t* data,
                                  std::size_t size) {
  std::lock_guard<std::mutex> lock(pub_mu_);
  auto it = client_pubs_.find({client, channel});
  if (it == client_pubs_.end()) return "client channel " + std::to_string(channel) + " unknown";
  const auto* info = static_cast<const msgs::TypeInfo*>(it->second.type);
  // The payload must decode as the advertised type (CDR with encapsulation header); the
  // subscribers (plants) then apply their own validation, as for any other publisher.
  try {
    std::ostringstream sink;
    info->print_yaml(data, size, sink);
  } catch (const std::exception& e) {
    return it->second.topic + ": payload is not a valid " + info->ros_name + ": " + e.what();
  }
  if (!it->second.pub->publish(std::vector<uint8_t>(data, data + size)))
    return it->second.topic + ": rejected by the middleware";
  return "";
}

}  // namespace pronk::foxglove
