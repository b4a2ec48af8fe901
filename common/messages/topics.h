#pragma once
// The one QoS table for every DDS topic tunnelfly uses, with the reason for each choice. Plain C++
// so that tests and docs can read it; common/messages/wire.cpp turns a row into a dds_qos_t.
#include <array>
#include <cstddef>

namespace tunnelfly::messages {

enum class Topic : int {
  kState = 0,
  kMap,
  kTrajectory,
  kMarkers,
  kEntrance,
  kEvent,
  kCommand,
  kAck,
  kVehicleHeartbeat,
  kGroundHeartbeat,
};
constexpr std::size_t kTopicCount = 10;

struct TopicQos {
  Topic topic;
  const char* name;       // DDS topic name
  bool reliable;          // false: best effort
  bool transient_local;   // false: volatile (late joiners get nothing old)
  int history_depth;      // KEEP_LAST depth per instance (writer history = late-joiner history)
  bool reader_keep_all;   // readers KEEP_ALL: a burst larger than history_depth (the vehicle's
                          // map replay) must not overwrite samples the reader has not taken yet
  double max_blocking_s;  // reliable writers: how long dds_write may block on a full history
  const char* reason;
};

// clang-format off
// Rows in Topic order (a table: kept out of the formatter, which once fused two rows):
//  state       best effort, volatile, keep-last 1: 20 Hz and only the newest matters; a
//              retransmitted old pose is worse than none.
//  map         reliable, transient-local, keep-last 64, may block 2 s: every update changes the
//              map; a late-joining ground gets the writer's last 64 updates, and VehicleLink
//              republishes its cached last full snapshot plus every region update since whenever
//              it sees a heartbeat with a new ground session id, so a (re)started ground always
//              gets the whole map even after more than 64 updates. Large snapshots can fill the
//              writer history (WhcHigh 500 KiB), hence the longer blocking time and a checked
//              return code. Readers are KEEP_ALL: the replay writes more than 64 updates in a
//              burst, and a keep-last-64 reader that has not taken them yet would drop the oldest
//              and break the map chain (seen on a loaded machine: the new ground stuck after the
//              full). Events are KEEP_ALL on the reader for the same reason.
//  trajectory  reliable, transient-local, keep-last 1 per (vehicle, kind): newest centre line and
//              executed path, each sent whole.
//  markers     reliable, transient-local, keep-last 1: the accumulated detections, sent whole.
//  entrance    reliable, transient-local, keep-last 1: the newest estimate.
//  event       reliable, transient-local, keep-last 32: recent context for a ground that joins
//              late.
//  command     reliable, VOLATILE, keep-last 16: a command is meant for now; a vehicle that
//              restarts must never replay an old "confirm entrance".
//  ack         reliable, volatile, keep-last 16: answers to commands in flight.
//  heartbeats  best effort, volatile, keep-last 1, both directions: periodic; a missing one is the
//              signal (MAVLink convention: ~1 Hz, lost after 4-5 missed).
// clang-format on
const std::array<TopicQos, kTopicCount>& topic_table();
const TopicQos& topic_qos(Topic topic);

}  // namespace tunnelfly::messages
