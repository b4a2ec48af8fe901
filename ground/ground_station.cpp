#include "ground/ground_station.h"

#include <chrono>
#include <cstdio>
#include <mutex>
#include <random>

#include "common/log/log.h"
#include "ground/ground_link.h"

namespace tunnelfly::ground {
namespace {

double monotonic_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

uint64_t random_u64() {
  std::random_device rd;
  return (static_cast<uint64_t>(rd()) << 32) | rd();
}

// Command ids unique across ground restarts: wall-clock milliseconds in the high bits.
uint64_t command_id_base() {
  using namespace std::chrono;
  const auto ms = duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
  return static_cast<uint64_t>(ms) << 16;
}

}  // namespace

std::string generate_token() {
  std::random_device rd;
  std::string token;
  char buf[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(buf, sizeof(buf), "%08x", rd());
    token += buf;
  }
  return token;
}

struct GroundStation::Impl {
  explicit Impl(const GroundStationConfig& c)
      : config(c),
        token(c.token.empty() ? generate_token() : c.token),
        link(c.domain_id),
        core(c.station, token, random_u64(), command_id_base()) {
    WebHandlers h;
    h.on_open = [this](int id) { with_core([&] { core.on_client_open(id); }); };
    h.on_close = [this](int id) { with_core([&] { core.on_client_close(id); }); };
    h.on_refused = [this](int id, const std::string& code, const std::string& msg) {
      with_core([&] { core.refuse_client_message(id, code, msg); });
    };
    // The DDS write happens under the core's lock, so the browser's "sent" (or "send_failed")
    // always precedes the vehicle's ack, which the DDS thread delivers through the same lock. A
    // DDS write does not wait on any browser (it blocks at most the writer's max_blocking_time).
    h.on_text = [this](int id, std::string_view text) {
      with_core([&] {
        const std::optional<messages::CommandSample> command =
            core.on_client_text(id, text, monotonic_s());
        if (!command) return;
        std::string error;
        if (!link.send_command(*command, &error)) {
          log::warn("command " + std::to_string(command->command.command_id) +
                    " not published: " + error);
          if (error.empty()) error = "write failed";
        }
        core.on_command_published(*command, error);
      });
    };
    server = std::make_unique<WebServer>(c.web, std::move(h), token);
  }

  // Runs fn on the core and delivers what it queued, under one lock so that every browser gets
  // messages in the order the core produced them (a newcomer's full map before later deltas).
  template <class Fn>
  void with_core(Fn&& fn) {
    std::lock_guard<std::mutex> lock(mutex);
    fn();
    if (!server) return;
    for (Outgoing& o : core.take_outgoing()) {
      if (o.client_id < 0) {
        server->broadcast(o.binary, o.data);
      } else {
        server->send(o.client_id, o.binary, o.data);
      }
    }
  }

  void step() {
    double wait_s = 0.01;
    {
      std::lock_guard<std::mutex> lock(mutex);
      wait_s = std::min(wait_s, core.next_due_s(monotonic_s()));
    }
    GroundInbox in = link.wait_and_take(wait_s);
    // States go out before the map work of the same wake-up (decode, voxel diff, deflate: a few
    // ms per update, tens for a replay), which would otherwise hold them in the outbox.
    with_core([&] {
      const double now = monotonic_s();
      for (const auto& h : in.heartbeats) core.on_vehicle_heartbeat(h, now);
      for (const auto& s : in.states) core.on_state(s.vehicle_id, s.sample, now, s.source_wall_s);
    });
    with_core([&] {
      const double now = monotonic_s();
      for (const auto& m : in.maps) {
        core.on_map(m.vehicle_id, m.sample, now);
        // Decoding a burst of map updates (a replay after a restart: megabytes) can take seconds
        // on a slow or loaded machine; the vehicle's link-loss watchdog must not wait for it.
        send_heartbeat_if_due();
      }
      for (const auto& t : in.trajectories) core.on_trajectory(t.vehicle_id, t.sample);
      for (const auto& m : in.markers) core.on_markers(m.vehicle_id, m.sample);
      for (const auto& e : in.entrances) core.on_entrance(e.vehicle_id, e.sample);
      for (const auto& e : in.events) core.on_event(e.vehicle_id, e.sample);
      for (const auto& a : in.acks) core.on_ack(a, now);
      core.tick(now);
      send_heartbeat_if_due();
    });
  }

  // Under the core's lock (with_core); a DDS write does not wait on any browser.
  void send_heartbeat_if_due() {
    const std::optional<messages::HeartbeatSample> hb = core.heartbeat_due(monotonic_s());
    if (!hb) return;
    std::string error;
    if (!link.send_heartbeat(*hb, &error)) log::warn("ground heartbeat not sent: " + error);
  }

  GroundStationConfig config;
  std::string token;
  GroundLink link;
  std::mutex mutex;
  StationCore core;
  std::unique_ptr<WebServer> server;
  std::atomic<bool> stopping{false};
};

GroundStation::GroundStation(const GroundStationConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}

GroundStation::~GroundStation() {
  // Stop the web server first: its handlers call into the core.
  impl_->server.reset();
}

const std::string& GroundStation::token() const { return impl_->token; }

void GroundStation::run() {
  while (!impl_->stopping.load()) impl_->step();
}

void GroundStation::stop() { impl_->stopping.store(true); }

}  // namespace tunnelfly::ground
