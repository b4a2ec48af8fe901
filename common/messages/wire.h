#pragma once
// DDS plumbing shared by the vehicle adapter (vehicle/transport) and the ground station: entity
// creation from the QoS table, and conversion between the plain samples (samples.h) and the
// idlc-generated C types. Includes dds/dds.h: include it from .cpp files only.
#include <dds/dds.h>

#include <cstdint>
#include <string>
#include <vector>

#include "common/messages/samples.h"
#include "common/messages/dds_profile.h"
#include "common/messages/topics.h"

namespace tunnelfly::messages {

// Text for a negative DDS return code, e.g. "DDS_RETCODE_TIMEOUT".
std::string retcode_text(dds_return_t rc);

// Owns a participant on one domain; readers and writers for any Topic are created from the table.
// Construction failures throw std::runtime_error naming the call and the return code.
class Participant {
 public:
  // Joins the domain as `identity` with the profile prepare_dds_profile() selects (secure by
  // default); an insecure profile is announced on stderr.
  Participant(uint32_t domain_id, DdsIdentity identity);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  const DdsProfile& profile() const { return profile_; }
  dds_entity_t create_writer(Topic topic);
  dds_entity_t create_reader(Topic topic);

 private:
  dds_entity_t topic_entity(Topic topic);
  DdsProfile profile_;
  dds_entity_t participant_ = 0;
  dds_entity_t topics_[kTopicCount] = {};
};

// A received sample with the vehicle_id key it carried and the writer's DDS source timestamp
// (wall clock of the sending host when dds_write ran [s since the Unix epoch]; 0 when not known).
template <class T>
struct Keyed {
  std::string vehicle_id;
  T sample;
  double source_wall_s = 0.0;
};

// Writes return the dds_write code (DDS_RETCODE_OK or negative, e.g. DDS_RETCODE_TIMEOUT).
dds_return_t write_state(dds_entity_t writer, const std::string& vehicle_id, const StateSample& s);
dds_return_t write_map(dds_entity_t writer, const std::string& vehicle_id, const MapSample& s);
dds_return_t write_trajectory(dds_entity_t writer, const std::string& vehicle_id,
                              const TrajectorySample& s);
dds_return_t write_markers(dds_entity_t writer, const std::string& vehicle_id,
                           const MarkerSample& s);
dds_return_t write_entrance(dds_entity_t writer, const std::string& vehicle_id,
                            const EntranceSample& s);
dds_return_t write_event(dds_entity_t writer, const std::string& vehicle_id, const EventSample& s);
dds_return_t write_command(dds_entity_t writer, const CommandSample& s);
dds_return_t write_ack(dds_entity_t writer, const AckSample& s);
dds_return_t write_heartbeat(dds_entity_t writer, const HeartbeatSample& s);

// Takes every sample available now (non-blocking). Samples with out-of-range enum octets are
// dropped and counted in *dropped when given.
std::vector<Keyed<StateSample>> take_states(dds_entity_t reader, int* dropped = nullptr);
std::vector<Keyed<MapSample>> take_maps(dds_entity_t reader);
std::vector<Keyed<TrajectorySample>> take_trajectories(dds_entity_t reader, int* dropped = nullptr);
std::vector<Keyed<MarkerSample>> take_markers(dds_entity_t reader);
std::vector<Keyed<EntranceSample>> take_entrances(dds_entity_t reader);
std::vector<Keyed<EventSample>> take_events(dds_entity_t reader, int* dropped = nullptr);
// Unknown command kinds are NOT dropped: the kind octet is kept so the receiver can reject it with
// an ack (raw_kind), and command.kind is left at kHold only when raw_kind is valid.
struct RawCommand {
  CommandSample sample;
  uint8_t raw_kind = 0;
  bool kind_valid = false;
};
std::vector<RawCommand> take_commands(dds_entity_t reader);
std::vector<AckSample> take_acks(dds_entity_t reader, int* dropped = nullptr);
std::vector<HeartbeatSample> take_heartbeats(dds_entity_t reader);

bool valid_mission_state(uint8_t raw);
bool valid_command_kind(uint8_t raw);
bool valid_command_result(uint8_t raw);

}  // namespace tunnelfly::messages
