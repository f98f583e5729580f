// CAN transport interface used by the bridge and the actuator emulator.
// Implementations: SocketCanTransport (Linux CAN_RAW) and VirtualCanEndpoint
// (in-process, virtual time). Calls never block longer than the given
// timeout, never allocate, and report errors as status codes.
#pragma once

#include <cstdint>

namespace pronk::hw_bridge {

constexpr int kMaxBuses = 4;

/// Classical CAN 2.0A/B frame. `id` carries the SocketCAN flags
/// (kErrFlag for error frames, kEffFlag for 29-bit IDs).
struct CanFrame {
  uint32_t id = 0;
  uint8_t dlc = 0;
  uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

constexpr uint32_t kEffFlag = 0x80000000u;
constexpr uint32_t kRtrFlag = 0x40000000u;
constexpr uint32_t kErrFlag = 0x20000000u;
constexpr uint32_t kSffMask = 0x000007FFu;
// Error classes (linux/can/error.h), in the id of an error frame.
constexpr uint32_t kErrTxTimeout = 0x1, kErrLostArb = 0x2, kErrCrtl = 0x4, kErrProt = 0x8,
                   kErrTrx = 0x10, kErrAck = 0x20, kErrBusOff = 0x40, kErrBusError = 0x80,
                   kErrRestarted = 0x100;
constexpr uint8_t kErrCrtlRxOverflow = 0x01, kErrCrtlTxOverflow = 0x02;

/// A received frame with the bus it came from and a CLOCK_REALTIME-like
/// receive stamp (kernel SO_TIMESTAMP, or virtual time).
struct RxFrame {
  CanFrame frame;
  int bus = 0;
  int64_t stamp_ns = 0;
};

enum class TxStatus {
  kOk,
  kNoBuffer,  ///< ENOBUFS / EAGAIN: queue full, frame dropped (caller retries next tick)
  kBusOff,    ///< controller bus-off
  kDown,      ///< interface down (ENETDOWN)
  kError,     ///< any other error
};

/// Per-bus counters (monotonic).
struct BusCounters {
  uint64_t tx_frames = 0;
  uint64_t tx_no_buffer = 0;
  uint64_t tx_errors = 0;
  uint64_t rx_frames = 0;
  uint64_t rx_error_frames = 0;
  uint64_t rx_overflow = 0;  ///< controller RX overflow reported in error frames, or socket drops
  uint64_t bus_off_events = 0;
  uint64_t restarts = 0;
  bool bus_off = false;  ///< latched until a "restarted" error frame arrives
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  virtual int numBuses() const = 0;
  /// Queues one frame on `bus`. Non-blocking.
  virtual TxStatus send(int bus, const CanFrame& frame) = 0;
  /// Receives up to `max_frames` frames, waiting at most `timeout_ns` (0 = poll) for the first.
  /// Returns the number received (>= 0) or -1 on a transport error.
  /// Error frames are returned (id has kErrFlag) and also update the counters.
  virtual int receive(RxFrame* out, int max_frames, int64_t timeout_ns) = 0;
  virtual const BusCounters& counters(int bus) const = 0;
};

/// Updates counters from an error frame; shared by the implementations.
inline void accountErrorFrame(const CanFrame& f, BusCounters* c) {
  ++c->rx_error_frames;
  const uint32_t cls = f.id & ~kErrFlag;
  if (cls & kErrBusOff) {
    if (!c->bus_off) ++c->bus_off_events;
    c->bus_off = true;
  }
  if (cls & kErrRestarted) {
    ++c->restarts;
    c->bus_off = false;
  }
  if ((cls & kErrCrtl) && (f.data[1] & kErrCrtlRxOverflow)) ++c->rx_overflow;
}

}  // namespace pronk::hw_bridge
