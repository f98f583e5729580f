// Deterministic in-process CAN network in virtual time.
//
// A VirtualCanNetwork holds up to kMaxBuses buses. Endpoints (one per node,
// e.g. bridge and emulator) attach to the network and implement
// CanTransport. A sent frame occupies the wire for its bit time (worst-case
// stuffing, configurable bitrate; 0 = instantaneous) after the frames queued
// before it, and is delivered to every other endpoint on the bus whose
// filter accepts it once virtual time reaches its end of transmission.
// Each endpoint has a bounded TX queue (frames not yet on the wire): a full
// queue returns kNoBuffer like ENOBUFS. Bus-off can be injected.
// Single-threaded: the test drives time with setTime().
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "pronk/hw_bridge/transport.hpp"

namespace pronk::hw_bridge {

/// Fixed-capacity FIFO (allocates once at construction).
template <typename T>
class FixedRing {
 public:
  explicit FixedRing(std::size_t capacity = 0) : buf_(capacity) {}
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == buf_.size(); }
  std::size_t size() const { return size_; }
  const T& front() const { return buf_[head_]; }
  bool push(const T& v) {
    if (full()) return false;
    buf_[(head_ + size_) % buf_.size()] = v;
    ++size_;
    return true;
  }
  void pop() {
    head_ = (head_ + 1) % buf_.size();
    --size_;
  }

 private:
  std::vector<T> buf_;
  std::size_t head_ = 0, size_ = 0;
};

/// Bits on the wire of a classical frame with an 11-bit ID and n data bytes,
/// including the 3-bit interframe space and the worst-case stuff bits.
int worstCaseFrameBits(int n_data_bytes);

class VirtualCanEndpoint;

class VirtualCanNetwork {
 public:
  struct Options {
    int num_buses = 1;
    double bitrate_bps = 1e6;      ///< 0 = no wire time
    int tx_queue_len = 64;         ///< per endpoint and bus, like txqueuelen
    int64_t extra_latency_ns = 0;  ///< driver/USB latency added to each delivery
  };
  VirtualCanNetwork();
  explicit VirtualCanNetwork(const Options& options);
  ~VirtualCanNetwork();

  /// Creates an endpoint; the network owns it.
  VirtualCanEndpoint* createEndpoint();

  void setTime(int64_t now_ns) { now_ns_ = now_ns; }
  int64_t now() const { return now_ns_; }
  int numBuses() const { return options_.num_buses; }
  const Options& options() const { return options_; }

  /// Fault injection: a bus-off bus rejects sends and emits error frames.
  void setBusOff(int bus, bool off);
  /// Fraction of wire time used on `bus` since the last call (bus load).
  double takeBusLoad(int bus);

 private:
  friend class VirtualCanEndpoint;
  struct Bus {
    int64_t busy_until_ns = 0;
    int64_t busy_accum_ns = 0;
    int64_t load_window_start_ns = 0;
    bool off = false;
  };
  void broadcastError(int bus, const CanFrame& err);

  Options options_;
  int64_t now_ns_ = 0;
  std::vector<Bus> buses_;
  std::vector<std::unique_ptr<VirtualCanEndpoint>> endpoints_;
};

class VirtualCanEndpoint final : public CanTransport {
 public:
  explicit VirtualCanEndpoint(VirtualCanNetwork* net);
  int numBuses() const override { return net_->numBuses(); }
  TxStatus send(int bus, const CanFrame& frame) override;
  /// Virtual time does not advance while waiting: timeout is ignored.
  int receive(RxFrame* out, int max_frames, int64_t timeout_ns) override;
  const BusCounters& counters(int bus) const override { return counters_[bus]; }

  /// Accept-filter like CAN_RAW_FILTER (rx_id & mask == id & mask). Empty = accept all.
  void addFilter(int bus, uint32_t id, uint32_t mask);
  /// Receive error frames (CAN_RAW_ERR_FILTER) with these classes.
  void setErrorMask(uint32_t mask) { err_mask_ = mask; }

 private:
  friend class VirtualCanNetwork;
  struct Filter {
    int bus;
    uint32_t id;
    uint32_t mask;
  };
  bool accepts(int bus, uint32_t id) const;
  void deliver(const RxFrame& rx);

  VirtualCanNetwork* net_;
  std::vector<Filter> filters_;
  uint32_t err_mask_ = 0;
  // Frames towards this endpoint, one FIFO per bus (the wire orders them);
  // receive() merges the bus heads by delivery time (deterministic).
  std::vector<FixedRing<RxFrame>> inbox_;
  // Wire start times of this endpoint's own frames still in its TX queue.
  std::vector<FixedRing<int64_t>> tx_pending_;
  BusCounters counters_[kMaxBuses];
};

}  // namespace pronk::hw_bridge
