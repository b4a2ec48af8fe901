#include "common/messages/topics.h"

namespace tunnelfly::messages {

const std::array<TopicQos, kTopicCount>& topic_table() {
  // Reasons are spelt out in topics.h; the strings here keep them visible at run time (--help,
  // logs).
  static const std::array<TopicQos, kTopicCount> table = {{
      {Topic::kState, "tunnelfly/state", false, false, 1, false, 0.0, "newest pose only"},
      {Topic::kMap, "tunnelfly/map", true, true, 64, true, 2.0,
       "every update matters; late joiners get history plus a republished full snapshot"},
      {Topic::kTrajectory, "tunnelfly/trajectory", true, true, 1, false, 0.1,
       "newest centre line and executed path per kind"},
      {Topic::kMarkers, "tunnelfly/markers", true, true, 1, false, 0.1, "accumulated detections"},
      {Topic::kEntrance, "tunnelfly/entrance", true, true, 1, false, 0.1,
       "newest entrance estimate"},
      {Topic::kEvent, "tunnelfly/event", true, true, 32, true, 0.1,
       "recent events for late joiners"},
      {Topic::kCommand, "tunnelfly/command", true, false, 16, false, 0.1,
       "volatile: never replay an old command"},
      {Topic::kAck, "tunnelfly/ack", true, false, 16, false, 0.1, "answers to commands in flight"},
      {Topic::kVehicleHeartbeat, "tunnelfly/vehicle_heartbeat", false, false, 1, false, 0.0,
       "periodic; absence is the signal"},
      {Topic::kGroundHeartbeat, "tunnelfly/ground_heartbeat", false, false, 1, false, 0.0,
       "periodic; absence is the signal"},
  }};
  return table;
}

const TopicQos& topic_qos(Topic topic) { return topic_table()[static_cast<std::size_t>(topic)]; }

}  // namespace tunnelfly::messages
