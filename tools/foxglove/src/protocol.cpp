#include "pronk/foxglove/protocol.hpp"

#include <nlohmann/json.hpp>

namespace pronk::foxglove {

using nlohmann::json;

std::string serverInfoJson(const ServerInfo& info) {
  json j = {{"op", "serverInfo"},
            {"name", info.name},
            {"capabilities", info.capabilities},
            {"supportedEncodings", info.supported_encodings},
            {"metadata", info.metadata}};
  if (!info.session_id.empty()) j["sessionId"] = info.session_id;
  return j.dump();
}

std::string advertiseJson(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertiseJson(const std::vector<uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string statusJson(int level, const std::string& message, const std::string& id) {
  json j = {{"op", "status"}, {"level", level}, {"message", message}};
  if (!id.empty()) j["id"] = id;
  return j.dump();
}

namespace {
void putLe(uint8_t* p, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
}  // namespace

void writeMessageDataHeader(uint32_t subscription_id, uint64_t timestamp_ns, uint8_t* out) {
  out[0] = kOpMessageData;
  putLe(out + 1, subscription_id, 4);
  putLe(out + 5, timestamp_ns, 8);
}

std::vector<uint8_t> messageDataFrame(uint32_t subscription_id, uint64_t timestamp_ns,
                                      const uint8_t* payload, std::size_t size) {
  std::vector<uint8_t> f(kMessageDataHeaderBytes + size);
  writeMessageDataHeader(subscription_id, timestamp_ns, f.data());
  if (size) std::copy(payload, payload + size, f.begin() + kMessageDataHeaderBytes);
  return f;
}

std::vector<uint8_t> timeFrame(uint64_t timestamp_ns) {
  std::vector<uint8_t> f(9);
  f[0] = kOpTime;
  putLe(f.data() + 1, timestamp_ns, 8);
  return f;
}

bool parseClientMessage(const uint8_t* frame, std::size_t size, ClientMessage& out,
                        std::string& error) {
  if (size < 5) {
    error = "binary message shorter than 5 bytes";
    return false;
  }
  if (frame[0] != kOpClientMessageData) {
    error = "unsupported binary opcode " + std::to_string(int(frame[0]));
    return false;
  }
  out.channel_id = static_cast<uint32_t>(frame[1]) | static_cast<uint32_t>(frame[2]) << 8 |
                   static_cast<uint32_t>(frame[3]) << 16 | static_cast<uint32_t>(frame[4]) << 24;
  out.data = frame + 5;
  out.size = size - 5;
  return true;
}

}  // namespace pronk::foxglove
