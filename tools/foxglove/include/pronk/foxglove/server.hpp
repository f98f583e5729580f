// Foxglove WebSocket server (protocol v1) on websocketpp + standalone asio, one I/O thread.
// Knows nothing of DDS: the bridge adds channels and hands it payloads.
//
// Flow control: publish() (any thread, e.g. the DDS executor) only appends to a bounded queue per
// client and subscription and wakes the I/O thread; it never waits for a socket. The I/O thread
// moves frames into websocketpp only while that connection has less than max_send_buffer_bytes
// buffered, so a slow client fills its own queues, whose oldest messages are dropped and counted
// (reported to that client as a `status` warning once per second and in stats()).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pronk/foxglove/protocol.hpp"

namespace pronk::foxglove {

struct ServerOptions {
  std::string address = "127.0.0.1";  //!< loopback by default
  uint16_t port = 8765;               //!< 0 = any free port (see Server::port())
  std::string name = "pronk";
  std::size_t queue_size = 200;  //!< messages per client and channel, >= 1
  //! per connection: websocketpp's buffer limit and the kernel socket send buffer (SO_SNDBUF)
  std::size_t max_send_buffer_bytes = 1u << 20;
  std::vector<std::string> capabilities;         //!< as announced in serverInfo
  std::vector<std::string> supported_encodings;  //!< client-publish encodings
  std::map<std::string, std::string> metadata;
  std::function<void(const std::string&)> log;  //!< info lines (stderr when empty)
};

/// A channel a client advertised for publishing.
struct ClientChannel {
  uint32_t id = 0;
  std::string topic, encoding, schema_name;
};

struct ServerCallbacks {
  /// Client advertised a channel (only with capability clientPublish): "" accepts, otherwise
  /// the reason, sent back as an error status. Runs on the I/O thread.
  std::function<std::string(uint64_t client, const ClientChannel&)> client_advertise;
  std::function<void(uint64_t client, uint32_t channel_id)> client_unadvertise;
  /// Client message on an accepted channel: "" ok, otherwise the reason (error status).
  std::function<std::string(uint64_t client, uint32_t channel_id, const uint8_t* data,
                            std::size_t size)>
      client_message;
  /// Client disconnected (its client channels are gone).
  std::function<void(uint64_t client)> client_closed;
};

/// Counters of one client subscription.
struct SubscriptionStats {
  uint64_t client = 0;
  uint32_t subscription_id = 0;
  uint32_t channel_id = 0;
  std::string topic;
  uint64_t queued = 0;   //!< messages accepted into the queue
  uint64_t sent = 0;     //!< handed to the socket
  uint64_t dropped = 0;  //!< discarded because the queue was full
};

class Server {
 public:
  /// Binds and starts the I/O thread. Throws std::runtime_error naming the address and port when
  /// the socket cannot be bound, std::invalid_argument on bad options.
  Server(ServerOptions options, ServerCallbacks callbacks = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  uint16_t port() const { return port_; }
  const ServerOptions& options() const { return options_; }

  /// Adds a channel (the id is assigned) and advertises it to every client. Thread-safe.
  uint32_t addChannel(Channel channel);
  /// Unadvertises; subscriptions on it end. Thread-safe.
  void removeChannel(uint32_t channel_id);
  /// True when at least one client subscribes to the channel. Thread-safe.
  bool hasSubscribers(uint32_t channel_id) const;
  /// Queues a payload (CDR with encapsulation header) for every subscriber of the channel.
  /// Never blocks on I/O. Thread-safe.
  void publish(uint32_t channel_id, uint64_t timestamp_ns,
               std::shared_ptr<const std::vector<uint8_t>> payload);
  /// Sends a Time frame (capability "time") to every client; coalesced to the latest value.
  void broadcastTime(uint64_t timestamp_ns);
  /// Sends a status message to one client (0 = all). Thread-safe.
  void sendStatus(uint64_t client, int level, const std::string& message);

  std::size_t clientCount() const;
  std::vector<SubscriptionStats> stats() const;
  /// Totals over every subscription that ever existed (including closed ones).
  uint64_t totalSent() const { return total_sent_.load(); }
  uint64_t totalDropped() const { return total_dropped_.load(); }

 private:
  struct Impl;
  ServerOptions options_;
  uint16_t port_ = 0;
  std::atomic<uint64_t> total_sent_{0}, total_dropped_{0};
  std::unique_ptr<Impl> impl_;
};

}  // namespace pronk::foxglove
