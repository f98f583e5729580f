// The pronk topic names and their QoS presets in one place (README "Topics"); nodes write
// services::topic::kJointStates and services::topic::qos(...) instead of string literals.
#pragma once

#include "pronk/services/qos.hpp"

namespace pronk::services::topic {

inline constexpr char kJointStates[] = "/pronk/joint_states";                 // SensorData, plant
inline constexpr char kBaseState[] = "/pronk/base_state";                     // SensorData, plant
inline constexpr char kJointCommand[] = "/pronk/joint_command";               // Default, -> plant
inline constexpr char kFeedforward[] = "/pronk/feedforward";                  // Latched, -> plant
inline constexpr char kEstop[] = "/pronk/estop";                              // Latched, -> plant
inline constexpr char kDiagnostics[] = "/pronk/diagnostics";                  // Default, components
inline constexpr char kReference[] = "/pronk/reference";                      // Latched, planner
inline constexpr char kStrideResult[] = "/pronk/stride_result";               // Default, learner
inline constexpr char kLearningStatus[] = "/pronk/learning_status";           // Default, learner
inline constexpr char kEstimatorBaseState[] = "/pronk/estimator/base_state";  // -> hw bridge
inline constexpr char kClock[] = "/clock";                       // Default, sim (--rtf != 1)
inline constexpr char kEpisodeService[] = "/pronk/sim/episode";  // Services, sim workers
inline constexpr char kPlanService[] = "/pronk/plan";            // Services, planner

/// State streams: best effort, the newest sample matters.
inline Qos sensorData() { return Qos::SensorData(); }
/// Commands, results, diagnostics: reliable, volatile.
inline Qos commands() { return Qos::Default(); }
/// Latest-value topics a late joiner must get (reference, feedforward, e-stop).
inline Qos latched() { return Qos::Latched(); }

}  // namespace pronk::services::topic
