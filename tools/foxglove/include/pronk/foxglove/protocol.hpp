// Foxglove WebSocket protocol v1 (subprotocol "foxglove.websocket.v1"): the JSON text messages
// and binary frames pronk's server sends and the client messages it parses. Pure encoding, no
// I/O, so the byte layout is unit-tested on its own. All binary integers are little-endian.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pronk::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

// Binary opcodes, server -> client.
inline constexpr uint8_t kOpMessageData = 0x01;
inline constexpr uint8_t kOpTime = 0x02;
// Binary opcodes, client -> server.
inline constexpr uint8_t kOpClientMessageData = 0x01;

// Status levels of the `status` operation.
inline constexpr int kStatusInfo = 0;
inline constexpr int kStatusWarning = 1;
inline constexpr int kStatusError = 2;

/// One advertised channel (a DDS topic with one type).
struct Channel {
  uint32_t id = 0;
  std::string topic;             //!< ROS name, "/pronk/joint_states"
  std::string encoding = "cdr";  //!< payload encoding
  std::string schema_name;       //!< "pronk_msgs/msg/JointState"
  std::string schema;            //!< message definition text (empty when unknown)
  std::string schema_encoding = "ros2msg";
};

struct ServerInfo {
  std::string name;
  std::vector<std::string> capabilities;
  std::vector<std::string> supported_encodings;  //!< for client publishing
  std::map<std::string, std::string> metadata;
  std::string session_id;
};

std::string serverInfoJson(const ServerInfo& info);
std::string advertiseJson(const std::vector<Channel>& channels);
std::string unadvertiseJson(const std::vector<uint32_t>& channel_ids);
/// `id` empty: no id field.
std::string statusJson(int level, const std::string& message, const std::string& id = "");

/// Size of the Message Data header: opcode (1) + subscription id (4) + timestamp (8).
inline constexpr std::size_t kMessageDataHeaderBytes = 13;
/// Writes the 13-byte Message Data header into `out` (which must hold kMessageDataHeaderBytes).
void writeMessageDataHeader(uint32_t subscription_id, uint64_t timestamp_ns, uint8_t* out);
/// Complete Message Data frame: header + payload.
std::vector<uint8_t> messageDataFrame(uint32_t subscription_id, uint64_t timestamp_ns,
                                      const uint8_t* payload, std::size_t size);
/// Time frame: opcode 0x02 + u64 timestamp.
std::vector<uint8_t> timeFrame(uint64_t timestamp_ns);

/// Client Message Data (client publishing): opcode 0x01, u32 client channel id, payload.
struct ClientMessage {
  uint32_t channel_id = 0;
  const uint8_t* data = nullptr;
  std::size_t size = 0;
};
/// False (with `error` set) on a wrong opcode or a frame shorter than 5 bytes.
bool parseClientMessage(const uint8_t* frame, std::size_t size, ClientMessage& out,
                        std::string& error);

}  // namespace pronk::foxglove
