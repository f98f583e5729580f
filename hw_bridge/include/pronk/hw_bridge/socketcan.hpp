// Linux SocketCAN transport: one CAN_RAW socket per bus (up to 4), all
// non-blocking in one epoll set; receive filters; error frames; kernel
// receive timestamps (SO_TIMESTAMP); ENOBUFS/EAGAIN counted (the caller's
// next tick retries with the latest command); bus-off tracked from error
// frames. Opening fails with a clear message where the kernel lacks AF_CAN.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pronk/hw_bridge/transport.hpp"

namespace pronk::hw_bridge {

class SocketCanTransport final : public CanTransport {
 public:
  struct Filter {
    uint32_t id;
    uint32_t mask;
  };
  struct Options {
    std::vector<std::string> interfaces;  ///< e.g. {"can0", "can1"}; bus index = position
    std::vector<Filter> filters;          ///< applied to every bus; empty = receive all
    uint32_t error_mask = kErrBusOff | kErrRestarted | kErrCrtl | kErrTxTimeout | kErrProt |
                          kErrTrx | kErrAck;  ///< CAN_RAW_ERR_FILTER (no BUSERROR: may flood)
    int sndbuf_bytes = 0;  ///< 0 = kernel default; small values surface ENOBUFS early
  };

  /// Opens and binds the sockets. Throws std::runtime_error naming the
  /// interface and errno text on failure (EAFNOSUPPORT: kernel without CAN).
  explicit SocketCanTransport(const Options& options);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  int numBuses() const override { return int(fds_.size()); }
  TxStatus send(int bus, const CanFrame& frame) override;
  int receive(RxFrame* out, int max_frames, int64_t timeout_ns) override;
  const BusCounters& counters(int bus) const override { return counters_[bus]; }

  /// Waits until any bus is readable or the timeout passes; false on timeout.
  bool waitReadable(int64_t timeout_ns);

  /// True when this kernel supports AF_CAN sockets.
  static bool kernelSupportsCan();

 private:
  int readOne(int bus, RxFrame* out);  // 1 frame, 0 nothing, -1 error
  std::vector<int> fds_;
  int epoll_fd_ = -1;
  BusCounters counters_[kMaxBuses];
};

}  // namespace pronk::hw_bridge
