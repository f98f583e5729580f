#include "pronk/hw_bridge/socketcan.hpp"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace pronk::hw_bridge {
namespace {

static_assert(kErrFlag == CAN_ERR_FLAG && kEffFlag == CAN_EFF_FLAG && kRtrFlag == CAN_RTR_FLAG,
              "flag constants must match linux/can.h");
static_assert(kErrBusOff == CAN_ERR_BUSOFF && kErrRestarted == CAN_ERR_RESTARTED &&
                  kErrCrtl == CAN_ERR_CRTL && kErrCrtlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW,
              "error class constants must match linux/can/error.h");

std::runtime_error sysError(const std::string& what) {
  return std::runtime_error("socketcan: " + what + ": " + strerror(errno));
}

}  // namespace

bool SocketCanTransport::kernelSupportsCan() {
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return false;
  close(fd);
  return true;
}

SocketCanTransport::SocketCanTransport(const Options& options) {
  if (options.interfaces.empty() || options.interfaces.size() > std::size_t(kMaxBuses)) {
    throw std::runtime_error("socketcan: need 1..4 interfaces");
  }
  epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
  if (epoll_fd_ < 0) throw sysError("epoll_create1");
  try {
    for (std::size_t b = 0; b < options.interfaces.size(); ++b) {
      const std::string& name = options.interfaces[b];
      const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
      if (fd < 0) {
        throw sysError("socket(PF_CAN) for " + name +
                       (errno == EAFNOSUPPORT ? " (kernel without CAN support)" : ""));
      }
      fds_.push_back(fd);
      const unsigned ifindex = if_nametoindex(name.c_str());
      if (ifindex == 0) throw sysError("if_nametoindex(" + name + ")");
      if (!options.filters.empty()) {
        std::vector<can_filter> f;
        for (const auto& x : options.filters) f.push_back({x.id, x.mask});
        if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f.data(),
                       socklen_t(f.size() * sizeof(can_filter))) < 0) {
          throw sysError("CAN_RAW_FILTER on " + name);
        }
      }
      can_err_mask_t err_mask = options.error_mask & CAN_ERR_MASK;
      if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
        throw sysError("CAN_RAW_ERR_FILTER on " + name);
      }
      const int one = 1;
      if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof(one)) < 0) {
        throw sysError("SO_TIMESTAMP on " + name);
      }
      // Count kernel receive-queue drops (SO_RXQ_OVFL cmsg).
      setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one));
      if (options.sndbuf_bytes > 0) {
        setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &options.sndbuf_bytes, sizeof(int));
      }
      sockaddr_can addr{};
      addr.can_family = AF_CAN;
      addr.can_ifindex = int(ifindex);
      if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
        throw sysError("bind " + name);
      }
      epoll_event ev{};
      ev.events = EPOLLIN;
      ev.data.u32 = uint32_t(b);
      if (epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev) < 0) throw sysError("epoll_ctl " + name);
    }
  } catch (...) {
    for (int fd : fds_) close(fd);
    close(epoll_fd_);
    throw;
  }
}

SocketCanTransport::~SocketCanTransport() {
  for (int fd : fds_) close(fd);
  if (epoll_fd_ >= 0) close(epoll_fd_);
}

TxStatus SocketCanTransport::send(int bus, const CanFrame& frame) {
  if (bus < 0 || bus >= numBuses() || frame.dlc > 8) return TxStatus::kError;
  BusCounters& c = counters_[bus];
  if (c.bus_off) {
    ++c.tx_errors;
    return TxStatus::kBusOff;
  }
  can_frame f{};
  f.can_id = frame.id;
  f.can_dlc = frame.dlc;
  memcpy(f.data, frame.data, 8);
  const ssize_t n = write(fds_[bus], &f, sizeof(f));
  if (n == ssize_t(sizeof(f))) {
    ++c.tx_frames;
    return TxStatus::kOk;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
    ++c.tx_no_buffer;
    return TxStatus::kNoBuffer;
  }
  ++c.tx_errors;
  if (n < 0 && errno == ENETDOWN) return TxStatus::kDown;
  return TxStatus::kError;
}

int SocketCanTransport::readOne(int bus, RxFrame* out) {
  can_frame f{};
  iovec iov{&f, sizeof(f)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  const ssize_t n = recvmsg(fds_[bus], &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
    return -1;
  }
  if (n != ssize_t(sizeof(f))) return 0;  // CAN FD or truncated frame: ignored
  out->bus = bus;
  out->stamp_ns = 0;
  for (cmsghdr* cm = CMSG_FIRSTHDR(&msg); cm; cm = CMSG_NXTHDR(&msg, cm)) {
    if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SCM_TIMESTAMP) {
      timeval tv;
      memcpy(&tv, CMSG_DATA(cm), sizeof(tv));
      out->stamp_ns = int64_t(tv.tv_sec) * 1000000000LL + int64_t(tv.tv_usec) * 1000LL;
    } else if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SO_RXQ_OVFL) {
      uint32_t drops;
      memcpy(&drops, CMSG_DATA(cm), sizeof(drops));
      counters_[bus].rx_overflow = drops;  // cumulative socket drops
    }
  }
  out->frame.id = f.can_id;
  out->frame.dlc = f.can_dlc > 8 ? 8 : f.can_dlc;
  memcpy(out->frame.data, f.data, 8);
  if (f.can_id & CAN_ERR_FLAG) {
    accountErrorFrame(out->frame, &counters_[bus]);
  } else {
    ++counters_[bus].rx_frames;
  }
  return 1;
}

bool SocketCanTransport::waitReadable(int64_t timeout_ns) {
  epoll_event evs[kMaxBuses];
  const int timeout_ms = int((timeout_ns + 999999) / 1000000);
  return epoll_wait(epoll_fd_, evs, kMaxBuses, timeout_ms) > 0;
}

int SocketCanTransport::receive(RxFrame* out, int max_frames, int64_t timeout_ns) {
  int n = 0;
  // Drain every bus without waiting first.
  for (int pass = 0; pass < 2; ++pass) {
    bool any = true;
    while (any && n < max_frames) {
      any = false;
      for (int b = 0; b < numBuses() && n < max_frames; ++b) {
        const int r = readOne(b, &out[n]);
        if (r < 0) return -1;
        if (r > 0) {
          ++n;
          any = true;
        }
      }
    }
    if (n > 0 || timeout_ns <= 0 || pass == 1) break;
    epoll_event evs[kMaxBuses];
    const int timeout_ms = int((timeout_ns + 999999) / 1000000);
    const int r = epoll_wait(epoll_fd_, evs, kMaxBuses, timeout_ms);
    if (r < 0 && errno != EINTR) return -1;
    if (r <= 0) break;
  }
  return n;
}

}  // namespace pronk::hw_bridge
