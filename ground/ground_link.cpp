#include "ground/ground_link.h"

#include "common/messages/wire.h"

namespace tunnelfly::ground {
namespace {

using messages::Topic;

template <class T>
std::vector<FromVehicle<T>> keyed(std::vector<messages::Keyed<T>> in) {
  std::vector<FromVehicle<T>> out;
  out.reserve(in.size());
  for (auto& k : in) out.push_back({std::move(k.vehicle_id), std::move(k.sample), k.source_wall_s});
  return out;
}

bool report(dds_return_t rc, std::string* error) {
  if (rc == DDS_RETCODE_OK) return true;
  if (error) *error = messages::retcode_text(rc);
  return false;
}

}  // namespace

bool GroundInbox::empty() const {
  return states.empty() && maps.empty() && trajectories.empty() && markers.empty() &&
         entrances.empty() && events.empty() && acks.empty() && heartbeats.empty();
}

struct GroundLink::Impl {
  explicit Impl(int domain_id) : participant(static_cast<uint32_t>(domain_id), messages::DdsIdentity::kGround) {
    for (Topic t : {Topic::kState, Topic::kMap, Topic::kTrajectory, Topic::kMarkers,
                    Topic::kEntrance, Topic::kEvent, Topic::kAck, Topic::kVehicleHeartbeat}) {
      readers[static_cast<int>(t)] = participant.create_reader(t);
    }
    command_writer = participant.create_writer(Topic::kCommand);
    heartbeat_writer = participant.create_writer(Topic::kGroundHeartbeat);
    waitset = dds_create_waitset(participant.handle());
    for (dds_entity_t r : readers) {
      if (r <= 0) continue;
      const dds_entity_t cond = dds_create_readcondition(r, DDS_ANY_STATE);
      dds_waitset_attach(waitset, cond, 0);
    }
  }

  dds_entity_t reader(Topic t) const { return readers[static_cast<int>(t)]; }

  messages::Participant participant;
  dds_entity_t readers[messages::kTopicCount] = {};
  dds_entity_t command_writer = 0;
  dds_entity_t heartbeat_writer = 0;
  dds_entity_t waitset = 0;
};

GroundLink::GroundLink(int domain_id) : impl_(std::make_unique<Impl>(domain_id)) {}
GroundLink::~GroundLink() = default;

GroundInbox GroundLink::wait_and_take(double timeout_s) {
  dds_waitset_wait(impl_->waitset, nullptr, 0, DDS_SECS(timeout_s));
  GroundInbox in;
  in.heartbeats = messages::take_heartbeats(impl_->reader(Topic::kVehicleHeartbeat));
  in.states = keyed(messages::take_states(impl_->reader(Topic::kState)));
  in.maps = keyed(messages::take_maps(impl_->reader(Topic::kMap)));
  in.trajectories = keyed(messages::take_trajectories(impl_->reader(Topic::kTrajectory)));
  in.markers = keyed(messages::take_markers(impl_->reader(Topic::kMarkers)));
  in.entrances = keyed(messages::take_entrances(impl_->reader(Topic::kEntrance)));
  in.events = keyed(messages::take_events(impl_->reader(Topic::kEvent)));
  in.acks = messages::take_acks(impl_->reader(Topic::kAck));
  return in;
}

bool GroundLink::send_command(const messages::CommandSample& command, std::string* error) {
  return report(messages::write_command(impl_->command_writer, command), error);
}

bool GroundLink::send_heartbeat(const messages::HeartbeatSample& heartbeat, std::string* error) {
  return report(messages::write_heartbeat(impl_->heartbeat_writer, heartbeat), error);
}

}  // namespace tunnelfly::ground
