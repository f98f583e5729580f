// MIT mini-cheetah actuator protocol (T-Motor AK series, bgkatz firmware and
// similar drives): pure packing / unpacking functions, no I/O, no allocation.
//
// Command (8 bytes, big-endian bit fields):
//   p 16 bit | v 12 bit | kp 12 bit | kd 12 bit | t_ff 12 bit
// Reply (ID = CAN_MASTER, motor id in data[0]):
//   DLC 6: id, p 16, v 12, i 12               (old bgkatz / SPIne)
//   DLC 7: ... + data[6] bus voltage 0..40 V  (bgkatz HEAD)
//   DLC 8: ... + data[6] temperature, data[7] error code (T-Motor AK)
// Special frames: data[0..6] = 0xFF, data[7] = 0xFC enter motor mode,
// 0xFD exit motor mode, 0xFE set zero.
//
// Value ranges differ per firmware and model, so they are data
// (ActuatorModel) rather than constants. The host clamps every field into its
// range before packing (the firmware does not, and an overflowing field
// corrupts its neighbours); clamping is reported so callers can count it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pronk::hw_bridge::can {

constexpr int kPositionBits = 16;
constexpr int kVelocityBits = 12;
constexpr int kGainBits = 12;
constexpr int kTorqueBits = 12;
constexpr uint32_t kMasterId = 0;  ///< Reply CAN ID of every motor (CAN_MASTER).

/// How data[6] / data[7] of a reply are interpreted.
enum class ReplyFormat {
  kTMotor,  ///< DLC 6 or 8; data[6] temperature (signed 8-bit deg C, unverified on hardware),
            ///< data[7] error code
  kBgkatz,  ///< DLC 6 or 7; data[6] bus voltage over 0..40 V
};

/// Value ranges of one actuator model / firmware version (motor side, output shaft).
struct ActuatorModel {
  std::string name;
  double p_max_rad = 12.5;           ///< position range [-p_max, p_max]
  double v_max_rad_s = 50.0;         ///< velocity range [-v_max, v_max]
  double t_max_Nm = 18.0;            ///< command torque range [-t_max, t_max]
  double kp_max_Nm_per_rad = 500.0;  ///< kp range [0, kp_max]
  double kd_max_Nms_per_rad = 5.0;   ///< kd range [0, kd_max]
  double reply_t_max_Nm = 18.0;      ///< torque scale of the reply's 12-bit current field
  ReplyFormat reply_format = ReplyFormat::kTMotor;
  double v_bus_max_V = 40.0;  ///< bgkatz voltage byte scale
};

/// Built-in table (reference note section 6; Go1-like models for the sim's Go1).
const std::vector<ActuatorModel>& builtinModels();
/// Looks a model up by name; nullptr when unknown.
const ActuatorModel* findBuiltinModel(const std::string& name);

/// Quantisation rounding. The bgkatz firmware truncates; the host rounds to
/// the nearest code (half the error, exact zero codes where they exist, and
/// every code round-trips exactly). The emulator uses kTruncate like firmware.
enum class Rounding { kNearest, kTruncate };

/// Maps x (already clamped to [lo, hi]) to an unsigned code of `bits` bits.
uint32_t floatToUint(double x, double lo, double hi, int bits,
                     Rounding rounding = Rounding::kNearest);
/// Inverse map of a code (bgkatz uint_to_float).
double uintToFloat(uint32_t code, double lo, double hi, int bits);
/// One least significant bit of a field.
inline double lsb(double lo, double hi, int bits) { return (hi - lo) / double((1u << bits) - 1u); }

/// Motor-side impedance command: tau = kp (p - p_m) + kd (v - v_m) + t_ff.
struct MitCommand {
  double p_rad = 0.0;
  double v_rad_s = 0.0;
  double kp_Nm_per_rad = 0.0;
  double kd_Nms_per_rad = 0.0;
  double t_ff_Nm = 0.0;
};

/// Bit mask of clamped fields reported by packCommand.
enum ClampBits : uint8_t { kClampP = 1, kClampV = 2, kClampKp = 4, kClampKd = 8, kClampT = 16 };

enum class PackStatus { kOk, kNotFinite };

/// Packs a command into 8 bytes after clamping each field into the model's
/// range. Non-finite fields are rejected (kNotFinite, `out` untouched).
/// `clamped` (optional) receives the ClampBits of the fields that were clamped.
PackStatus packCommand(const MitCommand& cmd, const ActuatorModel& model, uint8_t out[8],
                       uint8_t* clamped = nullptr);
/// Decodes a command frame as the firmware does (used by the emulator).
MitCommand unpackCommand(const uint8_t data[8], const ActuatorModel& model);

/// Decoded reply.
struct MitReply {
  uint8_t motor_id = 0;
  double p_rad = 0.0;
  double v_rad_s = 0.0;
  double t_Nm = 0.0;
  bool has_voltage = false;
  double v_bus_V = 0.0;
  bool has_temperature = false;
  double temperature_C = 0.0;
  bool has_error_code = false;
  uint8_t error_code =
      0;  ///< T-Motor: 0 none, 1 over temp, 2 over current, 3 over V, 4 under V, 5 encoder, 6 phase
};

enum class UnpackStatus { kOk, kBadLength };

/// Unpacks a reply of DLC 6, 7 or 8 according to the model's reply format.
UnpackStatus unpackReply(const uint8_t* data, int dlc, const ActuatorModel& model, MitReply* reply);
/// Packs a reply as firmware does (truncating); returns the DLC used (6, 7 or 8).
/// dlc: 6 always allowed; 7 only for kBgkatz; 8 only for kTMotor.
int packReply(const MitReply& reply, const ActuatorModel& model, int dlc, uint8_t out[8]);

enum class Special : uint8_t { kEnterMotorMode = 0xFC, kExitMotorMode = 0xFD, kSetZero = 0xFE };

/// Writes a special frame (FF x7 + code).
void specialFrame(Special which, uint8_t out[8]);
/// True when data is a special frame; `which` receives its code.
bool isSpecialFrame(const uint8_t* data, int dlc, Special* which);
/// All-zero command (kp = kd = t = 0, p = v = 0): sent before enter and exit motor mode.
void zeroCommandFrame(const ActuatorModel& model, uint8_t out[8]);

/// T-Motor error code names for diagnostics ("none", "over_temperature", ...).
const char* errorCodeName(uint8_t code);

}  // namespace pronk::hw_bridge::can
