#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pronk/hw_bridge/can_codec.hpp"

using namespace pronk::hw_bridge::can;

namespace {
const ActuatorModel& ak809() { return *findBuiltinModel("AK80-9"); }
}  // namespace

TEST(CanCodec, BuiltinModelsHaveReferenceRanges) {
  ASSERT_NE(findBuiltinModel("AK10-9"), nullptr);
  EXPECT_DOUBLE_EQ(findBuiltinModel("AK10-9")->t_max_Nm, 65.0);
  EXPECT_DOUBLE_EQ(findBuiltinModel("AK80-6")->v_max_rad_s, 76.0);
  EXPECT_DOUBLE_EQ(findBuiltinModel("AK80-64")->t_max_Nm, 144.0);
  EXPECT_DOUBLE_EQ(findBuiltinModel("Go1-hip-thigh")->t_max_Nm, 23.7);
  EXPECT_DOUBLE_EQ(findBuiltinModel("Go1-calf")->t_max_Nm, 35.55);
  EXPECT_EQ(findBuiltinModel("MiniCheetah")->reply_format, ReplyFormat::kBgkatz);
  EXPECT_EQ(findBuiltinModel("nope"), nullptr);
}

TEST(CanCodec, EveryCodeRoundTripsForAllFieldWidths) {
  for (const auto& m : builtinModels()) {
    const double ranges[5][2] = {{-m.p_max_rad, m.p_max_rad},
                                 {-m.v_max_rad_s, m.v_max_rad_s},
                                 {0.0, m.kp_max_Nm_per_rad},
                                 {0.0, m.kd_max_Nms_per_rad},
                                 {-m.t_max_Nm, m.t_max_Nm}};
    const int bits[5] = {16, 12, 12, 12, 12};
    for (int f = 0; f < 5; ++f) {
      const uint32_t n = 1u << bits[f];
      for (uint32_t c = 0; c < n; ++c) {
        const double x = uintToFloat(c, ranges[f][0], ranges[f][1], bits[f]);
        ASSERT_EQ(floatToUint(x, ranges[f][0], ranges[f][1], bits[f]), c)
            << m.name << " field " << f;
        ASSERT_EQ(floatToUint(x, ranges[f][0], ranges[f][1], bits[f], Rounding::kNearest), c);
      }
    }
  }
}

TEST(CanCodec, QuantisationErrorIsHalfLsbRoundedAndOneLsbTruncated) {
  const double lo = -18.0, hi = 18.0;
  const double q = lsb(lo, hi, 12);
  EXPECT_NEAR(q, 0.0087912, 1e-6);  // 8.8 mNm
  for (int k = 0; k <= 10000; ++k) {
    const double x = lo + (hi - lo) * k / 10000.0;
    const double xr = uintToFloat(floatToUint(x, lo, hi, 12), lo, hi, 12);
    EXPECT_LE(std::abs(xr - x), 0.5 * q + 1e-12);
    const double xt = uintToFloat(floatToUint(x, lo, hi, 12, Rounding::kTruncate), lo, hi, 12);
    EXPECT_LE(x - xt, q + 1e-12);
    EXPECT_GE(x - xt, -1e-12);  // truncation never rounds up
  }
  // Truncation bias at zero as documented in the reference note (t +-18 -> 2047 -> -0.0044 Nm).
  EXPECT_EQ(floatToUint(0.0, lo, hi, 12, Rounding::kTruncate), 2047u);
  EXPECT_NEAR(uintToFloat(2047, lo, hi, 12), -0.0044, 1e-4);
  // Thesis gains: Kp 60 -> 491/492, Kd 1 -> 819.
  EXPECT_EQ(floatToUint(60.0, 0, 500, 12), 491u);
  EXPECT_EQ(floatToUint(1.0, 0, 5, 12), 819u);
}

TEST(CanCodec, CommandGoldenVectorAndRoundTrip) {
  uint8_t d[8];
  MitCommand c;  // zero command
  ASSERT_EQ(packCommand(c, ak809(), d), PackStatus::kOk);
  // p 0 -> 32768 (0x8000), v 0 -> 2048 (0x800), kp 0 -> 0, kd 0 -> 0, t 0 -> 2048.
  const uint8_t expect[8] = {0x80, 0x00, 0x80, 0x00, 0x00, 0x00, 0x08, 0x00};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(d[i], expect[i]) << i;
  // Maxima: every field all ones except the special-frame guard on position.
  c = {12.5, 50.0, 500.0, 5.0, 18.0};
  ASSERT_EQ(packCommand(c, ak809(), d), PackStatus::kOk);
  EXPECT_EQ(d[0], 0xFF);
  EXPECT_EQ(d[2], 0xFF);
  EXPECT_EQ(d[3], 0xFF);
  EXPECT_EQ(d[7], 0xFF);
  c = {-12.5, -50.0, 0.0, 0.0, -18.0};
  ASSERT_EQ(packCommand(c, ak809(), d), PackStatus::kOk);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(d[i], 0x00) << i;

  c = {1.2345, -3.21, 60.0, 1.0, 4.5};
  uint8_t mask = 0xFF;
  ASSERT_EQ(packCommand(c, ak809(), d, &mask), PackStatus::kOk);
  EXPECT_EQ(mask, 0);
  const MitCommand r = unpackCommand(d, ak809());
  EXPECT_NEAR(r.p_rad, c.p_rad, 0.5 * lsb(-12.5, 12.5, 16) + 1e-12);
  EXPECT_NEAR(r.v_rad_s, c.v_rad_s, 0.5 * lsb(-50, 50, 12) + 1e-12);
  EXPECT_NEAR(r.kp_Nm_per_rad, c.kp_Nm_per_rad, 0.5 * lsb(0, 500, 12) + 1e-12);
  EXPECT_NEAR(r.kd_Nms_per_rad, c.kd_Nms_per_rad, 0.5 * lsb(0, 5, 12) + 1e-12);
  EXPECT_NEAR(r.t_ff_Nm, c.t_ff_Nm, 0.5 * lsb(-18, 18, 12) + 1e-12);
}

TEST(CanCodec, FieldsDoNotBleedIntoNeighbours) {
  // Sweep one field over its codes with the others fixed; the others must decode unchanged.
  const ActuatorModel& m = ak809();
  MitCommand base{0.3, -1.0, 10.0, 0.2, -2.0};
  uint8_t d[8];
  packCommand(base, m, d);
  const MitCommand b = unpackCommand(d, m);
  for (int k = 0; k <= 4095; k += 7) {
    MitCommand c = base;
    c.kp_Nm_per_rad = uintToFloat(uint32_t(k), 0, 500, 12);
    c.t_ff_Nm = uintToFloat(uint32_t(4095 - k), -18, 18, 12);
    packCommand(c, m, d);
    const MitCommand r = unpackCommand(d, m);
    EXPECT_DOUBLE_EQ(r.p_rad, b.p_rad);
    EXPECT_DOUBLE_EQ(r.v_rad_s, b.v_rad_s);
    EXPECT_DOUBLE_EQ(r.kd_Nms_per_rad, b.kd_Nms_per_rad);
    EXPECT_NEAR(r.kp_Nm_per_rad, c.kp_Nm_per_rad, 1e-9);
    EXPECT_NEAR(r.t_ff_Nm, c.t_ff_Nm, 1e-9);
  }
}

TEST(CanCodec, OutOfRangeIsClampedAndReported) {
  const ActuatorModel& m = ak809();
  uint8_t d[8], mask = 0;
  MitCommand c{20.0, -80.0, 900.0, -1.0, 1e6};
  ASSERT_EQ(packCommand(c, m, d, &mask), PackStatus::kOk);
  EXPECT_EQ(mask, kClampP | kClampV | kClampKp | kClampKd | kClampT);
  const MitCommand r = unpackCommand(d, m);
  EXPECT_NEAR(r.p_rad, 12.5, 1e-3);
  EXPECT_DOUBLE_EQ(r.v_rad_s, -50.0);
  EXPECT_DOUBLE_EQ(r.kp_Nm_per_rad, 500.0);
  EXPECT_DOUBLE_EQ(r.kd_Nms_per_rad, 0.0);
  EXPECT_DOUBLE_EQ(r.t_ff_Nm, 18.0);
  // Exactly at the bounds: not clamped.
  c = {-12.5, 50.0, 0.0, 5.0, -18.0};
  ASSERT_EQ(packCommand(c, m, d, &mask), PackStatus::kOk);
  EXPECT_EQ(mask, 0);
}

TEST(CanCodec, NonFiniteRejectedAndOutputUntouched) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double x : bad) {
    for (int f = 0; f < 5; ++f) {
      MitCommand c;
      double* fields[5] = {&c.p_rad, &c.v_rad_s, &c.kp_Nm_per_rad, &c.kd_Nms_per_rad, &c.t_ff_Nm};
      *fields[f] = x;
      uint8_t d[8] = {1, 2, 3, 4, 5, 6, 7, 8};
      EXPECT_EQ(packCommand(c, ak809(), d), PackStatus::kNotFinite);
      for (int i = 0; i < 8; ++i) EXPECT_EQ(d[i], i + 1);
    }
  }
}

TEST(CanCodec, CommandNeverLooksLikeSpecialFrame) {
  // All-max command with torque codes FFC..FFE would read as FC/FD/FE.
  const ActuatorModel& m = ak809();
  for (uint32_t t : {0xFFCu, 0xFFDu, 0xFFEu, 0xFFFu}) {
    MitCommand c{12.5, 50.0, 500.0, 5.0, uintToFloat(t, -18, 18, 12)};
    uint8_t d[8], mask = 0;
    ASSERT_EQ(packCommand(c, m, d, &mask), PackStatus::kOk);
    EXPECT_FALSE(isSpecialFrame(d, 8, nullptr)) << t;
  }
}

TEST(CanCodec, SpecialFrames) {
  uint8_t d[8];
  for (Special s : {Special::kEnterMotorMode, Special::kExitMotorMode, Special::kSetZero}) {
    specialFrame(s, d);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(d[i], 0xFF);
    EXPECT_EQ(d[7], uint8_t(s));
    Special w;
    ASSERT_TRUE(isSpecialFrame(d, 8, &w));
    EXPECT_EQ(w, s);
    EXPECT_FALSE(isSpecialFrame(d, 7, &w));
  }
  EXPECT_EQ(uint8_t(Special::kEnterMotorMode), 0xFC);
  EXPECT_EQ(uint8_t(Special::kExitMotorMode), 0xFD);
  EXPECT_EQ(uint8_t(Special::kSetZero), 0xFE);
  d[7] = 0xFB;
  EXPECT_FALSE(isSpecialFrame(d, 8, nullptr));
  d[7] = 0xFC;
  d[3] = 0xFE;
  EXPECT_FALSE(isSpecialFrame(d, 8, nullptr));
}

TEST(CanCodec, ReplyVariants678) {
  ActuatorModel tm = ak809();
  ActuatorModel bg = *findBuiltinModel("MiniCheetah");
  MitReply in;
  in.motor_id = 3;
  in.p_rad = -0.75;
  in.v_rad_s = 2.5;
  in.t_Nm = -3.3;
  in.temperature_C = 47;
  in.error_code = 2;
  in.v_bus_V = 24.0;
  uint8_t d[8];
  MitReply out;
  // 8 bytes, T-Motor
  ASSERT_EQ(packReply(in, tm, 8, d), 8);
  ASSERT_EQ(unpackReply(d, 8, tm, &out), UnpackStatus::kOk);
  EXPECT_EQ(out.motor_id, 3);
  EXPECT_NEAR(out.p_rad, in.p_rad, lsb(-12.5, 12.5, 16) + 1e-12);
  EXPECT_NEAR(out.v_rad_s, in.v_rad_s, lsb(-50, 50, 12) + 1e-12);
  EXPECT_NEAR(out.t_Nm, in.t_Nm, lsb(-18, 18, 12) + 1e-12);
  EXPECT_TRUE(out.has_temperature);
  EXPECT_DOUBLE_EQ(out.temperature_C, 47.0);
  EXPECT_TRUE(out.has_error_code);
  EXPECT_EQ(out.error_code, 2);
  EXPECT_FALSE(out.has_voltage);
  // 6 bytes: no extras.
  ASSERT_EQ(packReply(in, tm, 6, d), 6);
  ASSERT_EQ(unpackReply(d, 6, tm, &out), UnpackStatus::kOk);
  EXPECT_FALSE(out.has_temperature || out.has_error_code || out.has_voltage);
  EXPECT_NEAR(out.p_rad, in.p_rad, lsb(-12.5, 12.5, 16) + 1e-12);
  // 7 bytes, bgkatz: voltage.
  ASSERT_EQ(packReply(in, bg, 7, d), 7);
  ASSERT_EQ(unpackReply(d, 7, bg, &out), UnpackStatus::kOk);
  EXPECT_TRUE(out.has_voltage);
  EXPECT_NEAR(out.v_bus_V, 24.0, 40.0 / 255 + 1e-12);
  EXPECT_NEAR(out.v_rad_s, 2.5, lsb(-65, 65, 12) + 1e-12);
  // Format mismatches and bad lengths are rejected.
  EXPECT_EQ(unpackReply(d, 7, tm, &out), UnpackStatus::kBadLength);
  EXPECT_EQ(unpackReply(d, 8, bg, &out), UnpackStatus::kBadLength);
  EXPECT_EQ(unpackReply(d, 5, tm, &out), UnpackStatus::kBadLength);
  EXPECT_EQ(unpackReply(d, 9, tm, &out), UnpackStatus::kBadLength);
  // Negative temperature (signed byte).
  in.temperature_C = -12;
  packReply(in, tm, 8, d);
  unpackReply(d, 8, tm, &out);
  EXPECT_DOUBLE_EQ(out.temperature_C, -12.0);
}

TEST(CanCodec, ReplyGoldenBytesAndWrap) {
  const ActuatorModel& m = ak809();
  MitReply r;
  r.motor_id = 0x2A;
  r.p_rad = -12.5;   // code 0
  r.v_rad_s = 50.0;  // code 0xFFF
  r.t_Nm = -18.0;    // code 0
  uint8_t d[8];
  packReply(r, m, 6, d);
  const uint8_t expect[6] = {0x2A, 0x00, 0x00, 0xFF, 0xF0, 0x00};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(d[i], expect[i]) << i;
  // Multi-turn positions wrap at +-p_max like the firmware.
  r.p_rad = 12.5 + 1.0;
  packReply(r, m, 6, d);
  MitReply o;
  unpackReply(d, 6, m, &o);
  EXPECT_NEAR(o.p_rad, -12.5 + 1.0, 1e-3);
}

TEST(CanCodec, ErrorCodeNames) {
  EXPECT_STREQ(errorCodeName(0), "none");
  EXPECT_STREQ(errorCodeName(1), "over_temperature");
  EXPECT_STREQ(errorCodeName(2), "over_current");
  EXPECT_STREQ(errorCodeName(6), "phase_current_unbalance");
  EXPECT_STREQ(errorCodeName(99), "unknown");
}

// ---- Golden bytes written by hand from the MIT protocol definition (docs/hw_bridge.md):
// command  [p15:8][p7:0][v11:4][v3:0|kp11:8][kp7:0][kd11:4][kd3:0|t11:8][t7:0]
// reply    [id][p15:8][p7:0][v11:4][v3:0|i11:8][i7:0]([6] temp / voltage, [7] error)
// code = (x - min) (2^bits - 1) / (max - min); the host rounds to nearest, the firmware (and so
// packReply, which emulates it) truncates. The expected bytes below are NOT computed with the
// codec.

TEST(CanCodecGolden, CommandBytesFromTheProtocolDefinition) {
  // AK80-9: p +-12.5, v +-50, kp 0..500, kd 0..5, t +-18.
  //   p 1.0   -> 13.5 * 65535 / 25 = 35388.9 -> 35389 = 0x8A3D
  //   v -10   -> 40 * 4095 / 100   = 1638    -> 0x666
  //   kp 60   -> 60 * 4095 / 500   = 491.4   -> 491 = 0x1EB
  //   kd 1    -> 1 * 4095 / 5      = 819     -> 0x333
  //   t 0     -> 18 * 4095 / 36    = 2047.5  -> 2048 = 0x800 (nearest; firmware would truncate to
  //   2047)
  uint8_t d[8];
  ASSERT_EQ(packCommand({1.0, -10.0, 60.0, 1.0, 0.0}, ak809(), d), PackStatus::kOk);
  const uint8_t expect1[8] = {0x8A, 0x3D, 0x66, 0x61, 0xEB, 0x33, 0x38, 0x00};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(d[i], expect1[i]) << "byte " << i;

  //   p -0.5  -> 12 * 65535 / 25   = 31456.8 -> 31457 = 0x7AE1
  //   v 25    -> 75 * 4095 / 100   = 3071.25 -> 3071 = 0xBFF
  //   kp 500  -> 0xFFF; kd 0 -> 0x000
  //   t -9    -> 9 * 4095 / 36     = 1023.75 -> 1024 = 0x400 (truncation would give 0x3FF)
  ASSERT_EQ(packCommand({-0.5, 25.0, 500.0, 0.0, -9.0}, ak809(), d), PackStatus::kOk);
  const uint8_t expect2[8] = {0x7A, 0xE1, 0xBF, 0xFF, 0xFF, 0x00, 0x04, 0x00};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(d[i], expect2[i]) << "byte " << i;

  // A model with a different torque range: AK10-9 t +-65; t 13 -> 78 * 4095 / 130 = 2457 = 0x999.
  ASSERT_EQ(packCommand({0.0, 0.0, 0.0, 0.0, 13.0}, *findBuiltinModel("AK10-9"), d),
            PackStatus::kOk);
  EXPECT_EQ(d[6] & 0x0F, 0x9);
  EXPECT_EQ(d[7], 0x99);
}

TEST(CanCodecGolden, CommandDecodeAsFirmware) {
  // uint_to_float: x = code * span / (2^bits - 1) + min.
  const uint8_t d[8] = {0x8A, 0x3D, 0x66, 0x61, 0xEB, 0x33, 0x37, 0xFF};
  const MitCommand c = unpackCommand(d, ak809());
  EXPECT_NEAR(c.p_rad, 35389.0 * 25.0 / 65535.0 - 12.5, 1e-12);
  EXPECT_NEAR(c.v_rad_s, 1638.0 * 100.0 / 4095.0 - 50.0, 1e-12);
  EXPECT_NEAR(c.kp_Nm_per_rad, 491.0 * 500.0 / 4095.0, 1e-12);
  EXPECT_NEAR(c.kd_Nms_per_rad, 1.0, 1e-12);
  // t code 0x7FF = 2047: the firmware's zero (-0.0044 Nm, reference note).
  EXPECT_NEAR(c.t_ff_Nm, 2047.0 * 36.0 / 4095.0 - 18.0, 1e-12);
  EXPECT_NEAR(c.t_ff_Nm, -0.0044, 1e-4);
}

TEST(CanCodecGolden, ReplyBytesUseFirmwareTruncation) {
  // T-Motor DLC 8 reply of motor 5, AK80-9:
  //   p 0     -> 12.5 * 65535 / 25 = 32767.5 -> truncated 32767 = 0x7FFF
  //   v 0     -> 50 * 4095 / 100   = 2047.5  -> truncated 2047  = 0x7FF
  //   t 0     -> 18 * 4095 / 36    = 2047.5  -> truncated 2047  = 0x7FF (zero torque -> 2047)
  //   temp 41 C -> 0x29, error 0
  MitReply r;
  r.motor_id = 5;
  r.temperature_C = 41.0;
  uint8_t d[8];
  ASSERT_EQ(packReply(r, ak809(), 8, d), 8);
  const uint8_t expect0[8] = {0x05, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x29, 0x00};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(d[i], expect0[i]) << "byte " << i;

  //   p 1.0   -> 35388.9 -> truncated 35388 = 0x8A3C (nearest would be 0x8A3D)
  //   v 25    -> 3071.25 -> 3071 = 0xBFF
  //   t -9    -> 1023.75 -> truncated 1023 = 0x3FF (nearest would be 0x400)
  r.p_rad = 1.0;
  r.v_rad_s = 25.0;
  r.t_Nm = -9.0;
  r.temperature_C = -3.0;  // signed byte 0xFD
  r.error_code = 1;
  ASSERT_EQ(packReply(r, ak809(), 8, d), 8);
  const uint8_t expect1[8] = {0x05, 0x8A, 0x3C, 0xBF, 0xF3, 0xFF, 0xFD, 0x01};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(d[i], expect1[i]) << "byte " << i;

  // bgkatz DLC 7: bus voltage over 0..40 V in 8 bits, 24 V -> 24 * 255 / 40 = 153 = 0x99.
  const ActuatorModel& mc = *findBuiltinModel("MiniCheetah");  // v +-65
  MitReply b;
  b.motor_id = 2;
  b.v_rad_s = -65.0;  // code 0
  b.v_bus_V = 24.0;
  ASSERT_EQ(packReply(b, mc, 7, d), 7);
  const uint8_t expect2[7] = {0x02, 0x7F, 0xFF, 0x00, 0x07, 0xFF, 0x99};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(d[i], expect2[i]) << "byte " << i;
}

TEST(CanCodecGolden, ReplyDecodeUsesTheReplyTorqueScale) {
  // A model whose reply current field spans +-40 Nm while commands span +-18 Nm
  // (bgkatz: reply over +-(I_MAX + SENSE_BUFFER) KT GR).
  ActuatorModel m = ak809();
  m.reply_t_max_Nm = 40.0;
  // i code 0xBFF = 3071 -> 3071 * 80 / 4095 - 40 = 19.9951 Nm (with the command scale: 8.998).
  const uint8_t d[8] = {0x07, 0x80, 0x00, 0x80, 0x0B, 0xFF, 0x19, 0x00};
  MitReply r;
  ASSERT_EQ(unpackReply(d, 8, m, &r), UnpackStatus::kOk);
  EXPECT_EQ(r.motor_id, 7);
  EXPECT_NEAR(r.p_rad, 32768.0 * 25.0 / 65535.0 - 12.5, 1e-12);
  EXPECT_NEAR(r.v_rad_s, 2048.0 * 100.0 / 4095.0 - 50.0, 1e-12);
  EXPECT_NEAR(r.t_Nm, 3071.0 * 80.0 / 4095.0 - 40.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.temperature_C, 25.0);
  // And packing a reply uses the reply scale too: 20 Nm -> 60 * 4095 / 80 = 3071.25 -> 3071.
  MitReply in;
  in.motor_id = 7;
  in.t_Nm = 20.0;
  uint8_t out[8];
  packReply(in, m, 8, out);
  EXPECT_EQ(out[4] & 0x0F, 0x0B);
  EXPECT_EQ(out[5], 0xFF);
  // Commands keep the command scale: t 9 -> 27 * 4095 / 36 = 3071.25 -> 3071 = 0xBFF.
  uint8_t c[8];
  ASSERT_EQ(packCommand({0.0, 0.0, 0.0, 0.0, 9.0}, m, c), PackStatus::kOk);
  EXPECT_EQ(c[6] & 0x0F, 0x0B);
  EXPECT_EQ(c[7], 0xFF);
}
