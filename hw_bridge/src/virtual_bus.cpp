#include "pronk/hw_bridge/virtual_bus.hpp"

#include <stdexcept>

namespace pronk::hw_bridge {

int worstCaseFrameBits(int n) {
  // 47 + 8n bits incl. 3-bit IFS; stuffing applies to the 34 + 8n bits from
  // SOF to the CRC: at most floor((34 + 8n - 1) / 4) stuff bits.
  return 47 + 8 * n + (34 + 8 * n - 1) / 4;
}

VirtualCanNetwork::VirtualCanNetwork() : VirtualCanNetwork(Options{}) {}

VirtualCanNetwork::VirtualCanNetwork(const Options& options) : options_(options) {
  if (options_.num_buses < 1 || options_.num_buses > kMaxBuses) {
    throw std::invalid_argument("VirtualCanNetwork: num_buses must be in [1, 4]");
  }
  if (options_.tx_queue_len < 1) throw std::invalid_argument("VirtualCanNetwork: tx_queue_len < 1");
  buses_.resize(options_.num_buses);
}

VirtualCanNetwork::~VirtualCanNetwork() = default;

VirtualCanEndpoint* VirtualCanNetwork::createEndpoint() {
  endpoints_.push_back(std::make_unique<VirtualCanEndpoint>(this));
  return endpoints_.back().get();
}

void VirtualCanNetwork::setBusOff(int bus, bool off) {
  Bus& b = buses_.at(bus);
  if (b.off == off) return;
  b.off = off;
  CanFrame err;
  err.id = kErrFlag | (off ? kErrBusOff : kErrRestarted);
  err.dlc = 8;
  broadcastError(bus, err);
}

double VirtualCanNetwork::takeBusLoad(int bus) {
  Bus& b = buses_.at(bus);
  const int64_t window = now_ns_ - b.load_window_start_ns;
  const double load = window > 0 ? double(b.busy_accum_ns) / double(window) : 0.0;
  b.busy_accum_ns = 0;
  b.load_window_start_ns = now_ns_;
  return load;
}

void VirtualCanNetwork::broadcastError(int bus, const CanFrame& err) {
  for (auto& ep : endpoints_) {
    if ((ep->err_mask_ & (err.id & ~kErrFlag)) == 0) continue;
    RxFrame rx;
    rx.frame = err;
    rx.bus = bus;
    rx.stamp_ns = now_ns_;
    ep->deliver(rx);
  }
}

VirtualCanEndpoint::VirtualCanEndpoint(VirtualCanNetwork* net) : net_(net) {
  for (int b = 0; b < net->numBuses(); ++b) {
    inbox_.emplace_back(1024);
    tx_pending_.emplace_back(std::size_t(net->options().tx_queue_len));
  }
}

void VirtualCanEndpoint::addFilter(int bus, uint32_t id, uint32_t mask) {
  filters_.push_back({bus, id, mask});
}

bool VirtualCanEndpoint::accepts(int bus, uint32_t id) const {
  bool any_for_bus = false;
  for (const auto& f : filters_) {
    if (f.bus != bus) continue;
    any_for_bus = true;
    if ((id & f.mask) == (f.id & f.mask)) return true;
  }
  return !any_for_bus;
}

void VirtualCanEndpoint::deliver(const RxFrame& rx) {
  if (!inbox_[rx.bus].push(rx)) {
    ++counters_[rx.bus].rx_overflow;  // socket receive buffer overflow
  }
}

TxStatus VirtualCanEndpoint::send(int bus, const CanFrame& frame) {
  if (bus < 0 || bus >= net_->numBuses() || frame.dlc > 8) {
    ++counters_[bus < 0 || bus >= kMaxBuses ? 0 : bus].tx_errors;
    return TxStatus::kError;
  }
  BusCounters& c = counters_[bus];
  VirtualCanNetwork::Bus& b = net_->buses_[bus];
  if (b.off) {
    ++c.tx_errors;
    return TxStatus::kBusOff;
  }
  const int64_t now = net_->now_ns_;
  auto& pending = tx_pending_[bus];
  while (!pending.empty() && pending.front() <= now) pending.pop();  // already on the wire
  if (pending.full()) {
    ++c.tx_no_buffer;
    return TxStatus::kNoBuffer;
  }
  const double bitrate = net_->options_.bitrate_bps;
  const int64_t wire_ns =
      bitrate > 0 ? int64_t(double(worstCaseFrameBits(frame.dlc)) * 1e9 / bitrate) : 0;
  const int64_t start = b.busy_until_ns > now ? b.busy_until_ns : now;
  b.busy_until_ns = start + wire_ns;
  b.busy_accum_ns += wire_ns;
  pending.push(start);
  ++c.tx_frames;
  RxFrame rx;
  rx.frame = frame;
  rx.bus = bus;
  rx.stamp_ns = start + wire_ns + net_->options_.extra_latency_ns;
  for (auto& ep : net_->endpoints_) {
    if (ep.get() == this) continue;  // no local echo of own frames (RECV_OWN_MSGS off)
    if (!ep->accepts(bus, frame.id)) continue;
    ep->deliver(rx);
  }
  return TxStatus::kOk;
}

int VirtualCanEndpoint::receive(RxFrame* out, int max_frames, int64_t /*timeout_ns*/) {
  const int64_t now = net_->now_ns_;
  int n = 0;
  while (n < max_frames) {
    int best = -1;
    for (int b = 0; b < int(inbox_.size()); ++b) {
      if (inbox_[b].empty() || inbox_[b].front().stamp_ns > now) continue;
      if (best < 0 || inbox_[b].front().stamp_ns < inbox_[best].front().stamp_ns) best = b;
    }
    if (best < 0) break;
    out[n] = inbox_[best].front();
    inbox_[best].pop();
    if (out[n].frame.id & kErrFlag) {
      accountErrorFrame(out[n].frame, &counters_[best]);
    } else {
      ++counters_[best].rx_frames;
    }
    ++n;
  }
  return n;
}

}  // namespace pronk::hw_bridge
