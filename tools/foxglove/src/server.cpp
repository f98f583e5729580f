// Size (~620 lines): the foxglove.websocket.v1 server over websocketpp (handshake, channels,
// subscriptions, per-client queues and send-buffer flow control, client publish) in one Impl,
// because every handler runs on the one asio thread and shares its state.
#include "pronk/foxglove/server.hpp"

// websocketpp over standalone asio (Debian libwebsocketpp-dev + libasio-dev), C++11 std types.
#ifndef ASIO_STANDALONE
#define ASIO_STANDALONE
#endif
#ifndef _WEBSOCKETPP_CPP11_STL_
#define _WEBSOCKETPP_CPP11_STL_
#endif
#include <algorithm>
#include <chrono>
#include <deque>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace pronk::foxglove {

namespace {
using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using nlohmann::json;

struct Item {
  uint64_t timestamp_ns;
  std::shared_ptr<const std::vector<uint8_t>> payload;
};

struct Sub {
  uint32_t id = 0;
  uint32_t channel = 0;
  std::deque<Item> queue;
  uint64_t queued = 0, sent = 0, dropped = 0, reported_dropped = 0;
};

struct ClientState {
  uint64_t id = 0;
  Hdl hdl;
  std::map<uint32_t, Sub> subs;         // by subscription id
  std::map<uint32_t, uint32_t> sub_of;  // channel id -> subscription id
  std::set<uint32_t> client_channels;   // accepted client-publish channels
};

struct Outgoing {
  Hdl hdl;
  std::string text;             // JSON text frame, or
  std::vector<uint8_t> binary;  // binary frame
};
}  // namespace

struct Server::Impl {
  Server& self;
  ServerCallbacks cb;
  WsServer ws;
  std::thread io_thread;
  std::unique_ptr<asio::steady_timer> retry_timer, report_timer;
  bool retry_armed = false;  // I/O thread only

  mutable std::mutex mu;
  std::map<uint64_t, ClientState> clients;
  std::map<Hdl, uint64_t, std::owner_less<Hdl>> client_of;
  std::map<uint32_t, Channel> channels;
  std::map<uint32_t, int> subscribers;  // channel id -> subscription count
  uint32_t next_channel = 1;
  uint64_t next_client = 1;

  std::atomic<bool> flush_posted{false};
  std::atomic<bool> time_posted{false};
  std::atomic<uint64_t> time_ns{0};

  explicit Impl(Server& s) : self(s) {}

  void log(const std::string& line) const {
    if (self.options_.log)
      self.options_.log(line);
    else
      std::cerr << "pronk foxglove: " << line << "\n";
  }

  void sendAll(std::vector<Outgoing>& out) {
    for (Outgoing& o : out) {
      websocketpp::lib::error_code ec;
      if (!o.text.empty())
        ws.send(o.hdl, o.text, websocketpp::frame::opcode::text, ec);
      else
        ws.send(o.hdl, o.binary.data(), o.binary.size(), websocketpp::frame::opcode::binary, ec);
      // A failed send means the connection is closing; its close handler cleans up.
    }
    out.clear();
  }

  void post(std::function<void()> f) { asio::post(ws.get_io_service(), std::move(f)); }

  void requestFlush() {
    if (!flush_posted.exchange(true)) post([this] { flush(); });
  }

  // I/O thread: move queued messages into websocketpp while each connection's buffer has room.
  void flush() {
    flush_posted = false;
    struct Pending {
      Hdl hdl;
      uint32_t sub;
      Item item;
    };
    std::vector<Pending> pending;
    bool more = false;
    {
      std::lock_guard<std::mutex> lock(mu);
      for (auto& [id, c] : clients) {
        websocketpp::lib::error_code ec;
        auto con = ws.get_con_from_hdl(c.hdl, ec);
        if (ec || !con) continue;
        const std::size_t buffered = con->get_buffered_amount();
        if (buffered >= self.options_.max_send_buffer_bytes) {
          for (auto& [sid, s] : c.subs) more = more || !s.queue.empty();
          continue;
        }
        std::size_t budget = self.options_.max_send_buffer_bytes - buffered;
        bool any = true;
        while (budget > 0 && any) {  // round robin over the client's subscriptions
          any = false;
          for (auto& [sid, s] : c.subs) {
            if (s.queue.empty() || budget == 0) continue;
            Item it = std::move(s.queue.front());
            s.queue.pop_front();
            const std::size_t n = it.payload->size() + kMessageDataHeaderBytes;
            budget = n >= budget ? 0 : budget - n;
            ++s.sent;
            pending.push_back({c.hdl, sid, std::move(it)});
            any = true;
          }
        }
        for (auto& [sid, s] : c.subs) more = more || !s.queue.empty();
      }
    }
    self.total_sent_ += pending.size();
    std::vector<uint8_t> frame;
    for (const Pending& p : pending) {
      frame.resize(kMessageDataHeaderBytes + p.item.payload->size());
      writeMessageDataHeader(p.sub, p.item.timestamp_ns, frame.data());
      std::copy(p.item.payload->begin(), p.item.payload->end(),
                frame.begin() + kMessageDataHeaderBytes);
      websocketpp::lib::error_code ec;
      ws.send(p.hdl, frame.data(), frame.size(), websocketpp::frame::opcode::binary, ec);
    }
    // websocketpp has no "buffer drained" callback: poll again shortly while data waits.
    if (more && !retry_armed) {
      retry_armed = true;
      retry_timer->expires_after(std::chrono::milliseconds(2));
      retry_timer->async_wait([this](const asio::error_code& ec) {
        retry_armed = false;
        if (!ec) flush();
      });
    }
  }

  void flushTime() {
    time_posted = false;
    const uint64_t t = time_ns.load();
    std::vector<Outgoing> out;
    {
      std::lock_guard<std::mutex> lock(mu);
      for (auto& [id, c] : clients) {
        websocketpp::lib::error_code ec;
        auto con = ws.get_con_from_hdl(c.hdl, ec);
        // Time is coalesced: a congested client gets a later value instead of a backlog.
        if (ec || !con || con->get_buffered_amount() >= self.options_.max_send_buffer_bytes)
          continue;
        out.push_back({c.hdl, {}, timeFrame(t)});
      }
    }
    sendAll(out);
  }

  void reportDrops() {
    std::vector<Outgoing> out;
    std::vector<std::string> lines;
    {
      std::lock_guard<std::mutex> lock(mu);
      for (auto& [id, c] : clients) {
        for (auto& [sid, s] : c.subs) {
          if (s.dropped == s.reported_dropped) continue;
          s.reported_dropped = s.dropped;
          const std::string topic = channels.count(s.channel) ? channels[s.channel].topic : "?";
          const std::string msg = topic + ": " + std::to_string(s.dropped) +
                                  " messages dropped for this client (queue of " +
                                  std::to_string(self.options_.queue_size) + " full; " +
                                  std::to_string(s.queued) + " queued, " + std::to_string(s.sent) +
                                  " sent)";
          out.push_back({c.hdl, statusJson(kStatusWarning, msg, "drops" + topic), {}});
          lines.push_back("client " + std::to_string(id) + " " + msg);
        }
      }
    }
    for (const auto& l : lines) log(l);
    sendAll(out);
    armReport();
  }

  void armReport() {
    report_timer->expires_after(std::chrono::seconds(1));
    report_timer->async_wait([this](const asio::error_code& ec) {
      if (!ec) reportDrops();
    });
  }

  void onOpen(Hdl hdl) {
    std::vector<Outgoing> out;
    uint64_t id;
    {
      std::lock_guard<std::mutex> lock(mu);
      id = next_client++;
      ClientState& c = clients[id];
      c.id = id;
      c.hdl = hdl;
      client_of[hdl] = id;
      ServerInfo info;
      info.name = self.options_.name;
      info.capabilities = self.options_.capabilities;
      info.supported_encodings = self.options_.supported_encodings;
      info.metadata = self.options_.metadata;
      info.session_id = session_id;
      out.push_back({hdl, serverInfoJson(info), {}});
      std::vector<Channel> list;
      for (const auto& [cid, ch] : channels) list.push_back(ch);
      out.push_back({hdl, advertiseJson(list), {}});
    }
    std::string remote;
    websocketpp::lib::error_code ec;
    if (auto con = ws.get_con_from_hdl(hdl, ec)) remote = con->get_remote_endpoint();
    log("client " + std::to_string(id) + " connected from " + remote);
    sendAll(out);
  }

  void onClose(Hdl hdl) {
    uint64_t id = 0;
    std::vector<std::string> lines;
    {
      std::lock_guard<std::mutex> lock(mu);
      auto it = client_of.find(hdl);
      if (it == client_of.end()) return;
      id = it->second;
      client_of.erase(it);
      auto cit = clients.find(id);
      if (cit != clients.end()) {
        for (auto& [sid, s] : cit->second.subs) {
          --subscribers[s.channel];
          const std::string topic = channels.count(s.channel) ? channels[s.channel].topic : "?";
          lines.push_back("client " + std::to_string(id) + " " + topic + ": sent " +
                          std::to_string(s.sent) + ", dropped " + std::to_string(s.dropped));
        }
        clients.erase(cit);
      }
    }
    for (const auto& l : lines) log(l);
    log("client " + std::to_string(id) + " disconnected");
    if (cb.client_closed) cb.client_closed(id);
  }

  void status(Hdl hdl, int level, const std::string& msg) {
    websocketpp::lib::error_code ec;
    ws.send(hdl, statusJson(level, msg), websocketpp::frame::opcode::text, ec);
  }

  bool hasCapability(const std::string& c) const {
    for (const auto& x : self.options_.capabilities)
      if (x == c) return true;
    return false;
  }

  void onText(Hdl hdl, uint64_t id, const std::string& text) {
    json j;
    try {
      j = json::parse(text);
    } catch (const std::exception& e) {
      status(hdl, kStatusError, std::string("invalid JSON: ") + e.what());
      return;
    }
    const std::string op = j.is_object() && j.contains("op") && j["op"].is_string()
                               ? j["op"].get<std::string>()
                               : std::string();
    try {
      if (op == "subscribe") {
        onSubscribe(hdl, id, j.at("subscriptions"));
      } else if (op == "unsubscribe") {
        onUnsubscribe(id, j.at("subscriptionIds"));
      } else if (op == "advertise") {
        onClientAdvertise(hdl, id, j.at("channels"));
      } else if (op == "unadvertise") {
        onClientUnadvertise(id, j.at("channelIds"));
      } else {
        status(hdl, kStatusError,
               "unsupported operation '" + op + "' (capabilities: see serverInfo)");
      }
    } catch (const json::exception& e) {
      status(hdl, kStatusError, "malformed '" + op + "' message: " + e.what());
    }
  }

  void onSubscribe(Hdl hdl, uint64_t id, const json& list) {
    std::vector<std::string> errors;
    {
      std::lock_guard<std::mutex> lock(mu);
      auto cit = clients.find(id);
      if (cit == clients.end()) return;
      ClientState& c = cit->second;
      for (const json& s : list) {
        const uint32_t sid = s.at("id").get<uint32_t>();
        const uint32_t chan = s.at("channelId").get<uint32_t>();
        if (!channels.count(chan)) {
          errors.push_back("subscribe: unknown channel " + std::to_string(chan));
        } else if (c.subs.count(sid)) {
          errors.push_back("subscribe: subscription id " + std::to_string(sid) + " in use");
        } else if (c.sub_of.count(chan)) {
          errors.push_back("subscribe: already subscribed to channel " + std::to_string(chan));
        } else {
          Sub& sub = c.subs[sid];
          sub.id = sid;
          sub.channel = chan;
          c.sub_of[chan] = sid;
          ++subscribers[chan];
        }
      }
    }
    for (const auto& e : errors) status(hdl, kStatusError, e);
  }

  void onUnsubscribe(uint64_t id, const json& list) {
    std::lock_guard<std::mutex> lock(mu);
    auto cit = clients.find(id);
    if (cit == clients.end()) return;
    ClientState& c = cit->second;
    for (const json& v : list) {
      auto it = c.subs.find(v.get<uint32_t>());
      if (it == c.subs.end()) continue;  // unknown ids are ignored, as the spec allows
      --subscribers[it->second.channel];
      c.sub_of.erase(it->second.channel);
      c.subs.erase(it);
    }
  }

  void onClientAdvertise(Hdl hdl, uint64_t id, const json& list) {
    if (!hasCapability("clientPublish") || !cb.client_advertise) {
      status(hdl, kStatusError, "client publishing is disabled (start with --client-publish)");
      return;
    }
    for (const json& ch : list) {
      ClientChannel cc;
      cc.id = ch.at("id").get<uint32_t>();
      cc.topic = ch.at("topic").get<std::string>();
      cc.encoding = ch.at("encoding").get<std::string>();
      cc.schema_name = ch.value("schemaName", std::string());
      {
        std::lock_guard<std::mutex> lock(mu);
        if (clients[id].client_channels.count(cc.id)) {
          status(hdl, kStatusError,
                 "advertise: client channel " + std::to_string(cc.id) + " already advertised");
          continue;
        }
      }
      const std::string err = cb.client_advertise(id, cc);
      if (!err.empty()) {
        status(hdl, kStatusError, "advertise " + cc.topic + ": " + err);
        continue;
      }
      std::lock_guard<std::mutex> lock(mu);
      clients[id].client_channels.insert(cc.id);
    }
  }

  void onClientUnadvertise(uint64_t id, const json& list) {
    for (const json& v : list) {
      const uint32_t cid = v.get<uint32_t>();
      {
        std::lock_guard<std::mutex> lock(mu);
        auto cit = clients.find(id);
        if (cit == clients.end() || !cit->second.client_channels.erase(cid)) continue;
      }
      if (cb.client_unadvertise) cb.client_unadvertise(id, cid);
    }
  }

  void onBinary(Hdl hdl, uint64_t id, const std::string& payload) {
    ClientMessage m;
    std::string err;
    if (!parseClientMessage(reinterpret_cast<const uint8_t*>(payload.data()), payload.size(), m,
                            err)) {
      status(hdl, kStatusError, err);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      auto cit = clients.find(id);
      if (cit == clients.end()) return;
      if (!cit->second.client_channels.count(m.channel_id)) {
        err = "message on client channel " + std::to_string(m.channel_id) +
              " that was not advertised (or was rejected)";
      }
    }
    if (err.empty() && cb.client_message) err = cb.client_message(id, m.channel_id, m.data, m.size);
    if (!err.empty()) status(hdl, kStatusError, err);
  }

  std::string session_id;
};

Server::Server(ServerOptions options, ServerCallbacks callbacks)
    : options_(std::move(options)), impl_(std::make_unique<Impl>(*this)) {
  if (options_.queue_size < 1) throw std::invalid_argument("queue_size: must be >= 1");
  if (options_.max_send_buffer_bytes < 1024)
    throw std::invalid_argument("max_send_buffer_bytes: must be >= 1024");
  Impl& m = *impl_;
  m.cb = std::move(callbacks);
  m.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  m.ws.clear_access_channels(websocketpp::log::alevel::all);
  m.ws.clear_error_channels(websocketpp::log::elevel::all);
  m.ws.init_asio();
  m.ws.set_reuse_addr(true);
  m.retry_timer = std::make_unique<asio::steady_timer>(m.ws.get_io_service());
  m.report_timer = std::make_unique<asio::steady_timer>(m.ws.get_io_service());
  // After accept (the socket is open then; the socket-init handler runs too early for options).
  m.ws.set_tcp_post_init_handler([this](Hdl hdl) {
    websocketpp::lib::error_code wec;
    auto con = impl_->ws.get_con_from_hdl(hdl, wec);
    if (wec || !con) return;
    asio::ip::tcp::socket& s = con->get_socket();
    asio::error_code ec;
    s.set_option(asio::ip::tcp::no_delay(true), ec);  // live view: no Nagle delay
    // Bound the kernel's share too: send autotuning would otherwise buffer up to
    // net.ipv4.tcp_wmem's maximum (4 MB, seconds of data) for a client that stopped reading.
    s.set_option(asio::socket_base::send_buffer_size(static_cast<int>(
                     std::min<std::size_t>(options_.max_send_buffer_bytes, 1u << 30))),
                 ec);
  });
  m.ws.set_validate_handler([this](Hdl hdl) {
    auto con = impl_->ws.get_con_from_hdl(hdl);
    for (const std::string& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    }
    impl_->log(std::string("rejected a connection without subprotocol ") + kSubprotocol);
    return false;
  });
  m.ws.set_open_handler([this](Hdl h) { impl_->onOpen(h); });
  m.ws.set_close_handler([this](Hdl h) { impl_->onClose(h); });
  m.ws.set_fail_handler([this](Hdl h) { impl_->onClose(h); });
  m.ws.set_message_handler([this](Hdl h, WsServer::message_ptr msg) {
    uint64_t id = 0;
    {
      std::lock_guard<std::mutex> lock(impl_->mu);
      auto it = impl_->client_of.find(h);
      if (it == impl_->client_of.end()) return;
      id = it->second;
    }
    if (msg->get_opcode() == websocketpp::frame::opcode::text)
      impl_->onText(h, id, msg->get_payload());
    else
      impl_->onBinary(h, id, msg->get_payload());
  });

  asio::ip::address addr;
  try {
    addr = asio::ip::make_address(options_.address);
  } catch (const std::exception& e) {
    throw std::invalid_argument("address: not an IP address: '" + options_.address + "'");
  }
  websocketpp::lib::error_code ec;
  m.ws.listen(asio::ip::tcp::endpoint(addr, options_.port), ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + options_.address + ":" +
                             std::to_string(options_.port) + ": " + ec.message());
  }
  m.ws.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept connections: " + ec.message());
  asio::error_code aec;
  port_ = m.ws.get_local_endpoint(aec).port();
  m.armReport();
  m.io_thread = std::thread([this] {
    try {
      impl_->ws.run();
    } catch (const std::exception& e) {
      impl_->log(std::string("I/O thread stopped: ") + e.what());
    }
  });
}

Server::~Server() {
  Impl& m = *impl_;
  m.post([&m] {
    websocketpp::lib::error_code ec;
    m.ws.stop_listening(ec);
    m.retry_timer->cancel();
    m.report_timer->cancel();
    std::vector<Hdl> hdls;
    {
      std::lock_guard<std::mutex> lock(m.mu);
      for (auto& [id, c] : m.clients) hdls.push_back(c.hdl);
    }
    for (auto& h : hdls)
      m.ws.close(h, websocketpp::close::status::going_away, "server stopping", ec);
  });
  // Give the close handshakes a moment, then stop whatever is left (slow clients).
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (std::chrono::steady_clock::now() < deadline && !m.ws.stopped()) {
    if (clientCount() == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  m.ws.stop();
  if (m.io_thread.joinable()) m.io_thread.join();
}

uint32_t Server::addChannel(Channel channel) {
  std::vector<Outgoing> out;
  uint32_t id;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    id = impl_->next_channel++;
    channel.id = id;
    impl_->channels[id] = channel;
    const std::string msg = advertiseJson({channel});
    for (auto& [cid, c] : impl_->clients) out.push_back({c.hdl, msg, {}});
  }
  auto shared = std::make_shared<std::vector<Outgoing>>(std::move(out));
  impl_->post([this, shared] { impl_->sendAll(*shared); });
  return id;
}

void Server::removeChannel(uint32_t channel_id) {
  std::vector<Outgoing> out;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    if (!impl_->channels.erase(channel_id)) return;
    impl_->subscribers.erase(channel_id);
    const std::string msg = unadvertiseJson({channel_id});
    for (auto& [cid, c] : impl_->clients) {
      auto it = c.sub_of.find(channel_id);
      if (it != c.sub_of.end()) {
        c.subs.erase(it->second);
        c.sub_of.erase(it);
      }
      out.push_back({c.hdl, msg, {}});
    }
  }
  auto shared = std::make_shared<std::vector<Outgoing>>(std::move(out));
  impl_->post([this, shared] { impl_->sendAll(*shared); });
}

bool Server::hasSubscribers(uint32_t channel_id) const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  auto it = impl_->subscribers.find(channel_id);
  return it != impl_->subscribers.end() && it->second > 0;
}

void Server::publish(uint32_t channel_id, uint64_t timestamp_ns,
                     std::shared_ptr<const std::vector<uint8_t>> payload) {
  bool any = false;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    for (auto& [cid, c] : impl_->clients) {
      auto it = c.sub_of.find(channel_id);
      if (it == c.sub_of.end()) continue;
      Sub& s = c.subs[it->second];
      if (s.queue.size() >= options_.queue_size) {  // drop the oldest: a live view wants now
        s.queue.pop_front();
        ++s.dropped;
        ++total_dropped_;
      }
      s.queue.push_back({timestamp_ns, payload});
      ++s.queued;
      any = true;
    }
  }
  if (any) impl_->requestFlush();
}

void Server::broadcastTime(uint64_t timestamp_ns) {
  impl_->time_ns = timestamp_ns;
  if (!impl_->time_posted.exchange(true)) impl_->post([this] { impl_->flushTime(); });
}

void Server::sendStatus(uint64_t client, int level, const std::string& message) {
  std::vector<Outgoing> out;
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    for (auto& [cid, c] : impl_->clients)
      if (client == 0 || cid == client) out.push_back({c.hdl, statusJson(level, message), {}});
  }
  auto shared = std::make_shared<std::vector<Outgoing>>(std::move(out));
  impl_->post([this, shared] { impl_->sendAll(*shared); });
}

std::size_t Server::clientCount() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->clients.size();
}

std::vector<SubscriptionStats> Server::stats() const {
  std::vector<SubscriptionStats> out;
  std::lock_guard<std::mutex> lock(impl_->mu);
  for (const auto& [cid, c] : impl_->clients) {
    for (const auto& [sid, s] : c.subs) {
      SubscriptionStats st;
      st.client = cid;
      st.subscription_id = sid;
      st.channel_id = s.channel;
      auto ch = impl_->channels.find(s.channel);
      if (ch != impl_->channels.end()) st.topic = ch->second.topic;
      st.queued = s.queued;
      st.sent = s.sent;
      st.dropped = s.dropped;
      out.push_back(st);
    }
  }
  return out;
}

}  // namespace pronk::foxglove
