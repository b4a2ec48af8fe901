#pragma once
// The ground station's logic, free of DDS and Civetweb so it can be tested directly: keeps the
// latest telemetry, assembles the map, turns browser JSON into commands, matches acks, tracks the
// link, and queues the messages each browser should get. GroundStation (ground_station.h) feeds it
// from DDS and the WebSocket server and delivers what it queues. Not thread-safe: one lock outside.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/messages/samples.h"
#include "ground/command_parser.h"
#include "ground/voxel_map.h"

namespace tunnelfly::map_codec {
class MapDecoder;
}

namespace tunnelfly {
class ParamSet;
}

namespace tunnelfly::ground {

struct StationConfig {
  std::string vehicle_id = "tf1";    // the vehicle this station shows and commands
  double state_rate_hz = 20.0;       // state pushes to browsers, at most
  double map_rate_hz = 5.0;          // map delta frames to browsers, at most
  double link_rate_hz = 2.0;         // link status pushes
  double heartbeat_period_s = 1.0;   // ground heartbeat to the vehicle
  double link_loss_timeout_s = 5.0;  // vehicle heartbeat age after which the link counts as lost
  double ack_timeout_s = 3.0;        // a command without ack after this is reported as timed out
  double command_rate_per_s = 5.0;   // per browser connection
  double command_burst = 10.0;
  int history = 50;  // events and acks kept for browsers that connect later
};

// Declares ground.* parameters (vehicle_id is a string and comes from the command line).
void declare_params(ParamSet& params, StationConfig& config);

// A message for the browsers: to one client (client_id) or all (client_id < 0).
struct Outgoing {
  int client_id = -1;
  bool binary = false;
  std::string data;
};

class StationCore {
 public:
  // token: the secret browsers must send with each command. session_id: random per ground start.
  // command_id_base: first DDS command id (unique across ground restarts, e.g. from the clock).
  StationCore(const StationConfig& config, std::string token, uint64_t session_id,
              uint64_t command_id_base);
  ~StationCore();

  // --- from DDS (now_s: ground monotonic clock [s]) ---
  // sent_wall_s: the DDS source timestamp (vehicle wall clock, 0 if unknown); browsers get it as
  // "sent_wall_s" so they can tell how old the state is (same-host or NTP-synchronised clocks).
  void on_state(const std::string& vehicle_id, const messages::StateSample& s, double now_s,
                double sent_wall_s = 0.0);
  void on_map(const std::string& vehicle_id, const messages::MapSample& m, double now_s);
  void on_trajectory(const std::string& vehicle_id, const messages::TrajectorySample& t);
  void on_markers(const std::string& vehicle_id, const messages::MarkerSample& m);
  void on_entrance(const std::string& vehicle_id, const messages::EntranceSample& e);
  void on_event(const std::string& vehicle_id, const messages::EventSample& e);
  void on_ack(const messages::AckSample& a, double now_s);
  void on_vehicle_heartbeat(const messages::HeartbeatSample& hb, double now_s);

  // --- from browsers ---
  void on_client_open(int client_id);
  void on_client_close(int client_id);
  // A complete text message; returns the command to publish on DDS, if it passed every check.
  // The browser hears nothing of it until on_command_published() reports the write.
  std::optional<messages::CommandSample> on_client_text(int client_id, std::string_view text,
                                                        double now_s);
  // The DDS write of a command on_client_text() returned: error empty, the browser is told "sent";
  // otherwise an error "send_failed" with the reason, and no ack is awaited.
  void on_command_published(const messages::CommandSample& command, const std::string& error);
  // A message the transport refused before parsing (e.g. larger than the limit).
  void refuse_client_message(int client_id, const std::string& code, const std::string& message);

  // Periodic work: throttled state and map pushes, link status, ack timeouts.
  void tick(double now_s);
  // The ground heartbeat, when one is due.
  std::optional<messages::HeartbeatSample> heartbeat_due(double now_s);
  // Seconds until tick() next has something to do (for the caller's wait).
  double next_due_s(double now_s) const;

  std::vector<Outgoing> take_outgoing();

  // Introspection for tests and benchmarks.
  std::size_t map_voxel_count() const { return voxels_.voxel_count(); }
  uint64_t map_sequence() const { return voxels_.sequence(); }
  bool link_lost(double now_s) const;

 private:
  struct Client {
    RateLimiter limiter;
    std::map<uint64_t, uint64_t> client_to_ground_id;
  };
  struct Pending {
    int client_id;
    uint64_t client_command_id;
    CommandKind kind;
    double sent_s;
  };

  void push_all(std::string json_text);
  void push_one(int client_id, std::string json_text);
  void push_state(double now_s);
  void push_map(double now_s);
  void push_frame(int client_id, const MapFrame& frame);
  void push_link(double now_s);
  void expire_pending(double now_s);
  void reset_map();
  std::string state_json() const;
  std::string link_json(double now_s) const;
  void remember(std::deque<std::string>* log, std::string json_text);

  StationConfig config_;
  std::string token_;
  uint64_t session_id_;
  uint64_t next_command_id_;
  std::vector<Outgoing> outbox_;
  std::map<int, Client> clients_;
  std::map<uint64_t, Pending> pending_;

  // Latest telemetry of the watched vehicle (JSON kept ready for newcomers).
  std::optional<messages::StateSample> state_;
  double state_sent_wall_s_ = 0.0;
  bool state_pending_ = false;
  RateLimiter state_limiter_;
  double last_state_push_s_ = -1e9;
  double lateral_error_m_ = 0.0;
  std::vector<Vec3> centre_line_;
  std::map<int, std::string> trajectory_json_;  // by kind
  std::string markers_json_;
  std::string entrance_json_;
  std::deque<std::string> event_log_;
  std::deque<std::string> ack_log_;
  std::map<std::string, double> last_state_rx_by_vehicle_;  // every vehicle heard from

  // Map.
  std::unique_ptr<map_codec::MapDecoder> decoder_;
  VoxelMap voxels_;
  bool map_dirty_ = false;
  double last_map_push_s_ = -1e9;
  uint64_t map_rejected_ = 0;
  uint64_t map_frames_refused_ = 0;  // browser frames over map_frame.h's limits, not sent
  uint64_t map_rx_bytes_ = 0;  // compressed map bytes received from the vehicle (this session)
  std::string last_map_message_;

  // Link.
  bool vehicle_seen_ = false;
  uint64_t vehicle_session_ = 0;
  double last_vehicle_hb_rx_s_ = 0.0;
  messages::HeartbeatSample last_vehicle_hb_;
  double rtt_s_ = -1.0;
  double speed_min_mps_ = 0.0;
  double speed_max_mps_ = 0.0;
  uint64_t heartbeat_seq_ = 0;
  double last_heartbeat_tx_s_ = -1e9;
  double last_link_push_s_ = -1e9;
};

}  // namespace tunnelfly::ground
