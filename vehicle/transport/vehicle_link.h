#pragma once
// The vehicle side of the DDS link to the ground station. Plain C++ API (no DDS types here):
// tunnelfly-vehicle publishes telemetry through it, polls operator commands, sends acks and calls
// heartbeat() every tick. Single-threaded: call everything from the app's loop. See
// common/messages/topics.h for the QoS of each topic.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/messages/samples.h"
#include "common/types/mission.h"

namespace tunnelfly {
class ParamSet;
}

namespace tunnelfly::transport {

using messages::EntranceSample;
using messages::EventLevel;
using messages::EventSample;
using messages::MapSample;
using messages::MarkerSample;
using messages::StateSample;
using messages::TrajectoryKind;
using messages::TrajectorySample;

struct VehicleLinkConfig {
  std::string vehicle_id = "tf1";  // DDS key of every sample this vehicle sends
  int domain_id = 0;               // DDS domain
  double heartbeat_period_s = 1.0;
  double link_loss_timeout_s = 5.0;
  // Speed range advertised to the ground (its slider). Not a parameter of its own: the app copies
  // mission.speed.min/max here, so the ground offers exactly what the mission accepts.
  double speed_min_mps = 0.1;
  double speed_max_mps = 2.5;
  double map_cache_max_bytes = 16e6;  // region updates cached since the last full snapshot [B]
};

// Declares transport.link.* parameters (vehicle_id is a string and comes from the command line;
// the speed range comes from the mission).
void declare_params(ParamSet& params, VehicleLinkConfig& config);

struct LinkStats {
  uint64_t writes_ok = 0;
  uint64_t write_failures = 0;   // dds_write returned an error (e.g. DDS_RETCODE_TIMEOUT)
  std::string last_write_error;  // "<topic>: <retcode>"
  uint64_t map_replays = 0;      // cache republished for a new ground session
  uint64_t commands_received = 0;
  uint64_t invalid_commands = 0;  // unknown kind: rejected by the link itself
  uint64_t ground_sessions = 0;   // distinct ground session ids seen
  uint64_t foreign_heartbeats = 0;  // from a ground session this vehicle is not paired with
  uint64_t refused_commands = 0;    // from a ground session this vehicle is not paired with
};

// Something the link itself wants the operator to know (pairing, a second ground).
struct LinkEvent {
  bool warning = false;
  std::string text;
};

class VehicleLink {
 public:
  // Throws std::invalid_argument on a bad config and std::runtime_error if DDS cannot start.
  explicit VehicleLink(const VehicleLinkConfig& config);
  ~VehicleLink();
  VehicleLink(const VehicleLink&) = delete;
  VehicleLink& operator=(const VehicleLink&) = delete;

  // Each returns false when dds_write failed (counted in stats(), never thrown).
  bool publish_state(const StateSample& state);
  // update as common/map_codec's MapEncoder made it; t_s its sample time. Full snapshots reset the
  // replay cache; region updates are appended to it.
  bool publish_map(const map_codec::MapUpdate& update, double t_s);
  bool publish_trajectory(const TrajectorySample& trajectory);
  bool publish_markers(const MarkerSample& markers);
  bool publish_entrance(const EntranceSample& entrance);
  // event.seq is assigned here.
  bool publish_event(const EventSample& event);

  // Commands addressed to this vehicle that arrived since the last call, in arrival order. The
  // link applies no command policy (the mission owns it, duplicates included: it re-acks them);
  // only commands of an unknown kind, which OperatorCommand cannot carry, and commands from a
  // ground session other than the paired one (ground_pairing.h) are rejected here with an ack
  // and not returned.
  std::vector<OperatorCommand> poll_commands();
  // Stamped with the latest now_s given to heartbeat().
  bool ack(const CommandAck& ack);

  // Call every tick: reads ground heartbeats and sends this vehicle's heartbeat every period (and
  // at once after a ground heartbeat, as an echo for round-trip timing). Republishes the cached
  // full snapshot and the region updates since when a ground with a new session id appears or a
  // ground reports a broken map chain (map_need_full), at most once per heartbeat period.
  void heartbeat(double now_s);
  // Seconds since the last ground heartbeat (in the clock of now_s); +inf before the first one.
  double ground_heartbeat_age_s(double now_s) const;
  bool link_lost(double now_s) const;
  // True when region updates since the last full snapshot exceed map_cache_max_bytes, or a ground
  // joined and there is no full snapshot yet: the app should publish a full snapshot.
  bool full_snapshot_wanted() const;

  // Link events since the last call (pairing, re-pairing, a second ground); at most a few.
  std::vector<LinkEvent> take_events();

  const LinkStats& stats() const;
  const VehicleLinkConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::transport
