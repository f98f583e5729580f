#include "pronk/hw_bridge/can_codec.hpp"

#include <algorithm>
#include <cmath>

namespace pronk::hw_bridge::can {
namespace {

ActuatorModel makeModel(const char* name, double p, double v, double t, ReplyFormat fmt) {
  ActuatorModel m;
  m.name = name;
  m.p_max_rad = p;
  m.v_max_rad_s = v;
  m.t_max_Nm = t;
  m.reply_t_max_Nm = t;
  m.reply_format = fmt;
  return m;
}

double clampField(double x, double lo, double hi, uint8_t bit, uint8_t* mask) {
  if (x < lo) {
    *mask |= bit;
    return lo;
  }
  if (x > hi) {
    *mask |= bit;
    return hi;
  }
  return x;
}

}  // namespace

const std::vector<ActuatorModel>& builtinModels() {
  // Reference note section 6 (manual V1.0.8, TMotorCANControl, DFKI), first listed value.
  static const std::vector<ActuatorModel> models = {
      makeModel("AK10-9", 12.5, 50.0, 65.0, ReplyFormat::kTMotor),
      makeModel("AK60-6", 12.5, 45.0, 15.0, ReplyFormat::kTMotor),
      makeModel("AK70-10", 12.5, 50.0, 25.0, ReplyFormat::kTMotor),
      makeModel("AK80-6", 12.5, 76.0, 12.0, ReplyFormat::kTMotor),
      makeModel("AK80-6-V1", 95.5, 45.0, 18.0, ReplyFormat::kTMotor),
      makeModel("AK80-9", 12.5, 50.0, 18.0, ReplyFormat::kTMotor),
      makeModel("AK80-64", 12.5, 8.0, 144.0, ReplyFormat::kTMotor),
      makeModel("MiniCheetah", 12.5, 65.0, 18.0, ReplyFormat::kBgkatz),
      // Go1-like joint actuators (Go1 URDF effort limits: hip/thigh 23.7 Nm, calf 35.55 Nm).
      makeModel("Go1-hip-thigh", 12.5, 30.1, 23.7, ReplyFormat::kTMotor),
      makeModel("Go1-calf", 12.5, 20.06, 35.55, ReplyFormat::kTMotor),
  };
  return models;
}

const ActuatorModel* findBuiltinModel(const std::string& name) {
  for (const auto& m : builtinModels()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

uint32_t floatToUint(double x, double lo, double hi, int bits, Rounding rounding) {
  const double max_code = double((1u << bits) - 1u);
  double scaled = (x - lo) * max_code / (hi - lo);
  scaled = rounding == Rounding::kNearest ? std::floor(scaled + 0.5) : std::floor(scaled);
  if (!(scaled >= 0.0)) scaled = 0.0;  // also maps NaN to 0 defensively
  if (scaled > max_code) scaled = max_code;
  return static_cast<uint32_t>(scaled);
}

double uintToFloat(uint32_t code, double lo, double hi, int bits) {
  return double(code) * (hi - lo) / double((1u << bits) - 1u) + lo;
}

PackStatus packCommand(const MitCommand& cmd, const ActuatorModel& m, uint8_t out[8],
                       uint8_t* clamped) {
  if (!std::isfinite(cmd.p_rad) || !std::isfinite(cmd.v_rad_s) ||
      !std::isfinite(cmd.kp_Nm_per_rad) || !std::isfinite(cmd.kd_Nms_per_rad) ||
      !std::isfinite(cmd.t_ff_Nm)) {
    return PackStatus::kNotFinite;
  }
  uint8_t mask = 0;
  const double p = clampField(cmd.p_rad, -m.p_max_rad, m.p_max_rad, kClampP, &mask);
  const double v = clampField(cmd.v_rad_s, -m.v_max_rad_s, m.v_max_rad_s, kClampV, &mask);
  const double kp = clampField(cmd.kp_Nm_per_rad, 0.0, m.kp_max_Nm_per_rad, kClampKp, &mask);
  const double kd = clampField(cmd.kd_Nms_per_rad, 0.0, m.kd_max_Nms_per_rad, kClampKd, &mask);
  const double t = clampField(cmd.t_ff_Nm, -m.t_max_Nm, m.t_max_Nm, kClampT, &mask);
  const uint32_t pi = floatToUint(p, -m.p_max_rad, m.p_max_rad, kPositionBits);
  const uint32_t vi = floatToUint(v, -m.v_max_rad_s, m.v_max_rad_s, kVelocityBits);
  const uint32_t kpi = floatToUint(kp, 0.0, m.kp_max_Nm_per_rad, kGainBits);
  const uint32_t kdi = floatToUint(kd, 0.0, m.kd_max_Nms_per_rad, kGainBits);
  const uint32_t ti = floatToUint(t, -m.t_max_Nm, m.t_max_Nm, kTorqueBits);
  out[0] = uint8_t(pi >> 8);
  out[1] = uint8_t(pi & 0xFF);
  out[2] = uint8_t(vi >> 4);
  out[3] = uint8_t(((vi & 0xF) << 4) | (kpi >> 8));
  out[4] = uint8_t(kpi & 0xFF);
  out[5] = uint8_t(kdi >> 4);
  out[6] = uint8_t(((kdi & 0xF) << 4) | (ti >> 8));
  out[7] = uint8_t(ti & 0xFF);
  // An all-maximum command would read as a special frame (FF x7 FC..FE):
  // back the position off by one LSB so a command can never toggle motor mode.
  if (isSpecialFrame(out, 8, nullptr)) {
    out[1] = 0xFE;
    mask |= kClampP;
  }
  if (clamped) *clamped = mask;
  return PackStatus::kOk;
}

MitCommand unpackCommand(const uint8_t d[8], const ActuatorModel& m) {
  const uint32_t pi = (uint32_t(d[0]) << 8) | d[1];
  const uint32_t vi = (uint32_t(d[2]) << 4) | (d[3] >> 4);
  const uint32_t kpi = (uint32_t(d[3] & 0xF) << 8) | d[4];
  const uint32_t kdi = (uint32_t(d[5]) << 4) | (d[6] >> 4);
  const uint32_t ti = (uint32_t(d[6] & 0xF) << 8) | d[7];
  MitCommand c;
  c.p_rad = uintToFloat(pi, -m.p_max_rad, m.p_max_rad, kPositionBits);
  c.v_rad_s = uintToFloat(vi, -m.v_max_rad_s, m.v_max_rad_s, kVelocityBits);
  c.kp_Nm_per_rad = uintToFloat(kpi, 0.0, m.kp_max_Nm_per_rad, kGainBits);
  c.kd_Nms_per_rad = uintToFloat(kdi, 0.0, m.kd_max_Nms_per_rad, kGainBits);
  c.t_ff_Nm = uintToFloat(ti, -m.t_max_Nm, m.t_max_Nm, kTorqueBits);
  return c;
}

UnpackStatus unpackReply(const uint8_t* d, int dlc, const ActuatorModel& m, MitReply* r) {
  if (dlc < 6 || dlc > 8) return UnpackStatus::kBadLength;
  if (dlc == 7 && m.reply_format != ReplyFormat::kBgkatz) return UnpackStatus::kBadLength;
  if (dlc == 8 && m.reply_format != ReplyFormat::kTMotor) return UnpackStatus::kBadLength;
  const uint32_t pi = (uint32_t(d[1]) << 8) | d[2];
  const uint32_t vi = (uint32_t(d[3]) << 4) | (d[4] >> 4);
  const uint32_t ii = (uint32_t(d[4] & 0xF) << 8) | d[5];
  MitReply out;
  out.motor_id = d[0];
  out.p_rad = uintToFloat(pi, -m.p_max_rad, m.p_max_rad, kPositionBits);
  out.v_rad_s = uintToFloat(vi, -m.v_max_rad_s, m.v_max_rad_s, kVelocityBits);
  out.t_Nm = uintToFloat(ii, -m.reply_t_max_Nm, m.reply_t_max_Nm, kTorqueBits);
  if (dlc == 7) {
    out.has_voltage = true;
    out.v_bus_V = uintToFloat(d[6], 0.0, m.v_bus_max_V, 8);
  } else if (dlc == 8) {
    out.has_temperature = true;
    out.temperature_C = double(int8_t(d[6]));
    out.has_error_code = true;
    out.error_code = d[7];
  }
  *r = out;
  return UnpackStatus::kOk;
}

int packReply(const MitReply& r, const ActuatorModel& m, int dlc, uint8_t out[8]) {
  if (dlc == 7 && m.reply_format != ReplyFormat::kBgkatz) dlc = 6;
  if (dlc == 8 && m.reply_format != ReplyFormat::kTMotor) dlc = 6;
  if (dlc < 6 || dlc > 8) dlc = 6;
  auto clip = [](double x, double lo, double hi) { return std::min(std::max(x, lo), hi); };
  // Firmware truncation; position wraps at +-p_max like the firmware's
  // multi-turn counter (irrelevant for joints with < 2 output turns).
  double p = r.p_rad;
  const double span = 2.0 * m.p_max_rad;
  if (std::isfinite(p) && (p > m.p_max_rad || p < -m.p_max_rad)) {
    p = p - span * std::floor((p + m.p_max_rad) / span);
  }
  const uint32_t pi = floatToUint(clip(p, -m.p_max_rad, m.p_max_rad), -m.p_max_rad, m.p_max_rad,
                                  kPositionBits, Rounding::kTruncate);
  const uint32_t vi = floatToUint(clip(r.v_rad_s, -m.v_max_rad_s, m.v_max_rad_s), -m.v_max_rad_s,
                                  m.v_max_rad_s, kVelocityBits, Rounding::kTruncate);
  const uint32_t ii =
      floatToUint(clip(r.t_Nm, -m.reply_t_max_Nm, m.reply_t_max_Nm), -m.reply_t_max_Nm,
                  m.reply_t_max_Nm, kTorqueBits, Rounding::kTruncate);
  out[0] = r.motor_id;
  out[1] = uint8_t(pi >> 8);
  out[2] = uint8_t(pi & 0xFF);
  out[3] = uint8_t(vi >> 4);
  out[4] = uint8_t(((vi & 0xF) << 4) | (ii >> 8));
  out[5] = uint8_t(ii & 0xFF);
  out[6] = 0;
  out[7] = 0;
  if (dlc == 7) {
    out[6] = uint8_t(floatToUint(clip(r.v_bus_V, 0.0, m.v_bus_max_V), 0.0, m.v_bus_max_V, 8,
                                 Rounding::kTruncate));
  } else if (dlc == 8) {
    const double t = clip(std::round(r.temperature_C), -128.0, 127.0);
    out[6] = uint8_t(int8_t(t));
    out[7] = r.error_code;
  }
  return dlc;
}

void specialFrame(Special which, uint8_t out[8]) {
  for (int i = 0; i < 7; ++i) out[i] = 0xFF;
  out[7] = static_cast<uint8_t>(which);
}

bool isSpecialFrame(const uint8_t* d, int dlc, Special* which) {
  if (dlc != 8) return false;
  for (int i = 0; i < 7; ++i) {
    if (d[i] != 0xFF) return false;
  }
  if (d[7] < 0xFC || d[7] > 0xFE) return false;
  if (which) *which = static_cast<Special>(d[7]);
  return true;
}

void zeroCommandFrame(const ActuatorModel& model, uint8_t out[8]) {
  packCommand(MitCommand{}, model, out, nullptr);
}

const char* errorCodeName(uint8_t code) {
  switch (code) {
    case 0:
      return "none";
    case 1:
      return "over_temperature";
    case 2:
      return "over_current";
    case 3:
      return "over_voltage";
    case 4:
      return "under_voltage";
    case 5:
      return "encoder_fault";
    case 6:
      return "phase_current_unbalance";
    default:
      return "unknown";
  }
}

}  // namespace pronk::hw_bridge::can
