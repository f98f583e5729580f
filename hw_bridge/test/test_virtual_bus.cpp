#include <gtest/gtest.h>

#include "pronk/hw_bridge/virtual_bus.hpp"

using namespace pronk::hw_bridge;

namespace {
CanFrame frame(uint32_t id, uint8_t b0 = 0) {
  CanFrame f;
  f.id = id;
  f.dlc = 8;
  f.data[0] = b0;
  return f;
}
}  // namespace

TEST(VirtualBus, FrameBitsMatchReferenceNote) {
  // 8 bytes: 111..135 bits; 6 bytes: 95..115 bits (incl. IFS).
  EXPECT_EQ(worstCaseFrameBits(8), 135);
  EXPECT_EQ(worstCaseFrameBits(6), 115);
}

TEST(VirtualBus, DeliversAfterWireTimeToOthersOnly) {
  VirtualCanNetwork::Options o;
  o.num_buses = 2;
  VirtualCanNetwork net(o);
  auto* a = net.createEndpoint();
  auto* b = net.createEndpoint();
  RxFrame rx[8];
  ASSERT_EQ(a->send(1, frame(5, 0x11)), TxStatus::kOk);
  EXPECT_EQ(b->receive(rx, 8, 0), 0);  // still on the wire
  net.setTime(134999);
  EXPECT_EQ(b->receive(rx, 8, 0), 0);
  net.setTime(135000);
  ASSERT_EQ(b->receive(rx, 8, 0), 1);
  EXPECT_EQ(rx[0].bus, 1);
  EXPECT_EQ(rx[0].frame.id, 5u);
  EXPECT_EQ(rx[0].frame.data[0], 0x11);
  EXPECT_EQ(rx[0].stamp_ns, 135000);
  EXPECT_EQ(a->receive(rx, 8, 0), 0);  // no own echo
  EXPECT_EQ(b->counters(1).rx_frames, 1u);
  EXPECT_EQ(a->counters(1).tx_frames, 1u);
}

TEST(VirtualBus, SerialisesFramesAndFiltersById) {
  VirtualCanNetwork net;
  auto* a = net.createEndpoint();
  auto* b = net.createEndpoint();
  b->addFilter(0, 0, kEffFlag | kRtrFlag | kSffMask);  // only ID 0
  a->send(0, frame(0, 1));
  a->send(0, frame(3, 2));
  a->send(0, frame(0, 3));
  net.setTime(3 * 135000);
  RxFrame rx[8];
  ASSERT_EQ(b->receive(rx, 8, 0), 2);
  EXPECT_EQ(rx[0].frame.data[0], 1);
  EXPECT_EQ(rx[1].frame.data[0], 3);
  EXPECT_EQ(rx[1].stamp_ns, 3 * 135000);  // third frame on the wire
}

TEST(VirtualBus, FullTxQueueReturnsNoBuffer) {
  VirtualCanNetwork::Options o;
  o.tx_queue_len = 10;
  VirtualCanNetwork net(o);
  auto* a = net.createEndpoint();
  net.createEndpoint();
  int ok = 0, nobuf = 0;
  for (int i = 0; i < 15; ++i) {
    const TxStatus s = a->send(0, frame(1));
    ok += s == TxStatus::kOk;
    nobuf += s == TxStatus::kNoBuffer;
  }
  // The first frame starts on the wire at once; 10 wait in the queue.
  EXPECT_EQ(ok, 11);
  EXPECT_EQ(nobuf, 4);
  EXPECT_EQ(a->counters(0).tx_no_buffer, 4u);
  net.setTime(10 * 135000);  // queue drained
  EXPECT_EQ(a->send(0, frame(1)), TxStatus::kOk);
}

TEST(VirtualBus, BusOffInjectionEmitsErrorFrames) {
  VirtualCanNetwork net;
  auto* a = net.createEndpoint();
  auto* b = net.createEndpoint();
  a->setErrorMask(kErrBusOff | kErrRestarted);
  net.setBusOff(0, true);
  EXPECT_EQ(a->send(0, frame(1)), TxStatus::kBusOff);
  RxFrame rx[4];
  ASSERT_EQ(a->receive(rx, 4, 0), 1);
  EXPECT_TRUE(rx[0].frame.id & kErrFlag);
  EXPECT_TRUE(a->counters(0).bus_off);
  EXPECT_EQ(a->counters(0).bus_off_events, 1u);
  EXPECT_EQ(b->receive(rx, 4, 0), 0);  // no error mask: no error frames
  net.setBusOff(0, false);
  ASSERT_EQ(a->receive(rx, 4, 0), 1);
  EXPECT_FALSE(a->counters(0).bus_off);
  EXPECT_EQ(a->counters(0).restarts, 1u);
  EXPECT_EQ(a->send(0, frame(1)), TxStatus::kOk);
}

TEST(VirtualBus, BusLoadAccounting) {
  VirtualCanNetwork net;
  auto* a = net.createEndpoint();
  net.createEndpoint();
  for (int i = 0; i < 4; ++i) a->send(0, frame(1));
  net.setTime(1000000);  // 1 ms window, 4 x 135 us = 54 %
  EXPECT_NEAR(net.takeBusLoad(0), 0.54, 1e-9);
}
