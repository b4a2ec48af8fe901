#pragma once
// Plain C++ forms of the wire messages (common/messages/tunnelfly_msgs.idl). The vehicle adapter
// and the ground station speak these; only common/messages/wire.cpp knows the generated C types.
#include <cstdint>
#include <string>
#include <vector>

#include "common/map_codec/map_update.h"
#include "common/math/types.h"
#include "common/types/mission.h"

namespace tunnelfly::messages {

struct StateSample {
  double t_s = 0.0;                  // sample time [s]
  Vec3 p_world_body = Vec3::Zero();  // [m]
  Vec3 v_world = Vec3::Zero();       // [m/s]
  Quat q_world_body = Quat::Identity();
  MissionState mission_state = MissionState::kInit;
  double speed_setpoint_mps = 0.0;
  double clearance_m = 0.0;  // to the nearest occupied voxel [m]
  int tracked_features = 0;
  int landmark_observations = -1;     // the VIO's evidence in its last frame; -1 = not measured
  double reprojection_rms_px = -1.0;  // [px]; -1 = not measured
  std::string estimator_health;       // ok, degraded: why, lost: why, initialising: why
};

// Compressed map update as common/map_codec produces it (sequence, full, resolution, box, zstd
// OctoMap bytes), plus its sample time.
struct MapSample {
  double t_s = 0.0;
  map_codec::MapUpdate update;
};

enum class TrajectoryKind : uint8_t { kCentreLine = 0, kExecuted = 1 };

struct TrajectorySample {
  uint64_t id = 0;
  TrajectoryKind kind = TrajectoryKind::kCentreLine;
  double t_s = 0.0;
  std::vector<Vec3> points;  // world [m]
};

struct MarkerSample {
  double t_s = 0.0;
  std::vector<int> ids;
  std::vector<Vec3> p_world;  // one per id [m]
  std::vector<int> counts;    // detections per id
};

struct EntranceSample {
  double t_s = 0.0;
  Vec3 center_world = Vec3::Zero();   // [m]
  Vec3 normal_world = Vec3::UnitX();  // unit, into the tunnel
  double confidence = 0.0;            // 0..1
  std::string status;
};

enum class EventLevel : uint8_t { kInfo = 0, kWarning = 1, kError = 2 };

struct EventSample {
  uint64_t seq = 0;  // filled by the sender
  double t_s = 0.0;
  MissionState from = MissionState::kInit;
  MissionState to = MissionState::kInit;
  EventLevel level = EventLevel::kInfo;
  std::string text;
};

// A command as it travels on DDS (the browser token never does).
struct CommandSample {
  std::string vehicle_id;   // addressee
  double t_s = 0.0;         // ground send time [s]
  uint64_t session_id = 0;  // the sending ground's session (its heartbeat's session_id)
  OperatorCommand command;
};

struct AckSample {
  std::string vehicle_id;  // sender
  double t_s = 0.0;
  CommandAck ack;
};

struct HeartbeatSample {
  std::string vehicle_id;
  uint64_t session_id = 0;  // new value: the peer restarted
  uint64_t seq = 0;
  double t_s = 0.0;            // sender clock [s]
  uint64_t echo_seq = 0;       // last peer heartbeat received (0: none)
  double echo_t_s = 0.0;       // its t_s (peer clock)
  double echo_hold_s = 0.0;    // receive-to-send delay [s]
  double speed_min_mps = 0.0;  // vehicle only
  double speed_max_mps = 0.0;
  uint64_t map_seq = 0;        // ground only: last map update applied
  bool map_need_full = false;  // ground only: please republish the full map
};

}  // namespace tunnelfly::messages
