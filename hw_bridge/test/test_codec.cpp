#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pronk/hw_bridge/can_codec.hpp"

using namespace pronk::can;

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
