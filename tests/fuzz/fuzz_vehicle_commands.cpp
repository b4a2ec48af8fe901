// libFuzzer target: the vehicle's command handler. An input is a script of what the network and
// the flight can do to it: ground heartbeats and commands from four sessions (command ids new,
// repeated, 0 or 2^64-1; any kind octet; speeds NaN, +-inf, at and just outside the range, raw
// bits; issuers empty, long, invalid UTF-8, or naming the vehicle's own internal issuers),
// simulated time passing, the pose estimate turning unhealthy, the entrance going out of view, the
// clearance collapsing. Each command goes the way a received one goes on the vehicle: the pairing
// and kind checks (transport::admit_command), then Mission::handle, on the mission test rig (a real
// planner and trajectory server, a vehicle that follows the reference, an analytic tunnel).
// After every step the policy of mission.h is checked, so a rule that breaks is a crash report:
// - only the paired session's commands of a known kind and not under the vehicle's own issuers
//   ("auto-confirm", "link-loss") are admitted; an admitted one is acked with its own id and a
//   reason, and a repeated (issuer, id) gets the first ack's result;
// - confirm is accepted only in AWAIT_OPERATOR, not held, estimate healthy, and starts APPROACH;
// - a speed is taken only if finite and inside [speed_min, speed_max], the set point never leaves it;
// - hold is never accepted inside the tunnel; resume only when held or STUCK;
// - ABORT is final, HOVER after the exit ends only in ABORT;
// - the reference the vehicle flies stays finite and below 1.5 x speed_max.
// Input layout: a sequence of records, each an op octet (op % 8) and its operands:
//   0 t: run 10 * (t + 1) ticks of 10 ms     1 s: ground heartbeat from session s % 4
//   2 s k i v [8] n: command from session s % 4, kind octet k, id selector i, speed selector v
//     (< 15: a table of edge values, else 8 raw octets of a double), issuer selector n
//   3: toggle the estimate's health   4: toggle the entrance's visibility
//   5 c: clearance as measured / 0 / NaN   6, 7: one tick
// The committed seeds are written by make_vehicle_command_seeds.py (one flight script each).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <utility>

#include "common/log/log.h"
#include "tests/unit/mission/mission_rig.h"
#include "vehicle/transport/ground_pairing.h"

namespace {

using tunnelfly::CommandAck;
using tunnelfly::CommandKind;
using tunnelfly::CommandResult;
using tunnelfly::MissionState;
using tunnelfly::OperatorCommand;
using tunnelfly::mission::testing::MissionRig;

constexpr long kMaxTicks = 3000;      // 30 s of simulated time per input (keeps an input < ~1 s)
constexpr int kMaxCommands = 256;
constexpr double kLinkLossTimeoutS = 5.0;
constexpr std::array<uint64_t, 4> kSessions = {0x1111111111111111ULL, 0x2222222222222222ULL, 0,
                                               ~0ULL};

void require(bool ok) {
  if (!ok) std::abort();  // libFuzzer reports it as a crash with the input
}

// Reads the input front to back; past the end every read is 0.
class Bytes {
 public:
  Bytes(const uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool done() const { return pos_ >= size_; }
  uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint64_t u64() {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | u8();
    return v;
  }
  double f64() {
    const uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

 private:
  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

double speed_value(Bytes& in, double lo, double hi) {
  const double table[] = {std::nan(""), INFINITY, -INFINITY, 0.0, -0.0, -1.0,
                          std::nextafter(lo, 0.0), lo, 0.5, 1.0, 1.5, hi,
                          std::nextafter(hi, 1e9), 1e308, 5e-324};
  const uint8_t sel = in.u8();
  constexpr std::size_t n = sizeof table / sizeof table[0];
  return sel < n ? table[sel] : in.f64();
}

std::string issuer(uint8_t sel) {
  switch (sel % 6) {
    case 0: return "operator";
    case 1: return "auto-confirm";  // the vehicle's own issuers: an operator may not pose as them
    case 2: return "link-loss";
    case 3: return "";
    case 4: return std::string(300, 'x');
    default: return "\xff\xfe\xc3";
  }
}

// The oracle's own reading of mission.h ("inside" = IN_TUNNEL, RECOVER, STUCK, EXIT), on purpose
// not mission::inside_tunnel(): a wrong product definition must not pass its own check.
bool inside_tunnel(MissionState s) {
  return s == MissionState::kInTunnel || s == MissionState::kRecover ||
         s == MissionState::kStuck || s == MissionState::kExit;
}

class Harness {
 public:
  Harness() : pairing_(kLinkLossTimeoutS) {}

  void run(Bytes& in) {
    while (!in.done() && rig_.ticks < kMaxTicks && commands_ < kMaxCommands) {
      const uint8_t op = in.u8();
      switch (op % 8) {
        case 0: advance(10 * (1 + in.u8())); break;
        case 1: pairing_.on_heartbeat(kSessions[in.u8() % 4], rig_.t); break;
        case 2: command(in); break;
        case 3: rig_.healthy = !rig_.healthy; break;
        case 4: rig_.entrance_visible = !rig_.entrance_visible; break;
        case 5: collapse_clearance(in.u8()); break;
        default: advance(1); break;
      }
    }
  }

 private:
  void advance(long ticks) {
    for (long i = 0; i < ticks && rig_.ticks < kMaxTicks; ++i) {
      const MissionState before = rig_.mission.state();
      rig_.tick();
      healthy_seen_ = rig_.healthy;
      check_transition(before, rig_.mission.state());
      check_reference();
    }
  }

  void collapse_clearance(uint8_t sel) {
    if (sel % 3 == 0) rig_.clearance_override.reset();
    else rig_.clearance_override = sel % 3 == 1 ? 0.0 : std::nan("");
  }

  void command(Bytes& in) {
    ++commands_;
    const uint64_t session = kSessions[in.u8() % 4];
    const uint8_t raw_kind = in.u8();
    const uint64_t id = command_id(in.u8(), in);
    const auto& cfg = rig_.mission.config();
    OperatorCommand c;
    c.command_id = id;
    c.value = speed_value(in, cfg.speed_min_mps, cfg.speed_max_mps);
    c.issuer = issuer(in.u8());
    const bool kind_valid = raw_kind <= static_cast<uint8_t>(CommandKind::kResume);
    if (kind_valid) c.kind = static_cast<CommandKind>(raw_kind);

    const auto admission =
        tunnelfly::transport::admit_command(pairing_, session, c, raw_kind, kind_valid);
    if (admission.refusal) {
      require(admission.refusal->command_id == id && !admission.refusal->reason.empty());
      require(admission.refusal->result == CommandResult::kRejected);
      return;
    }
    // Admitted: from the paired session, a known kind, not under the vehicle's own issuers.
    require(pairing_.paired() && *pairing_.paired() == session && kind_valid);
    require(c.issuer != "auto-confirm" && c.issuer != "link-loss");
    deliver(c);
  }

  uint64_t command_id(uint8_t sel, Bytes& in) {
    switch (sel % 5) {
      case 0: return ++next_id_;
      case 1: return next_id_;  // a repeat of the last new id
      case 2: return 0;
      case 3: return ~0ULL;
      default: return in.u64();
    }
  }

  void deliver(const OperatorCommand& c) {
    const MissionState before = rig_.mission.state();
    const bool held_before = rig_.mission.held();
    const double v_before = rig_.mission.speed_setpoint();
    const auto key = std::make_pair(c.issuer, c.command_id);
    const auto first = first_results_.find(key);

    const CommandAck ack = rig_.mission.handle(c, rig_.t);
    rig_.collect_events();
    const MissionState after = rig_.mission.state();
    const bool ok = ack.result == CommandResult::kAccepted;
    require(ack.command_id == c.command_id && !ack.reason.empty());
    check_transition(before, after);
    if (first != first_results_.end()) {
      require(ack.result == first->second);  // duplicate: nothing executed again
      require(after == before && rig_.mission.speed_setpoint() == v_before);
      return;
    }
    first_results_.emplace(key, ack.result);
    check_policy(c, ok, before, after, held_before, v_before);
  }

  void check_policy(const OperatorCommand& c, bool ok, MissionState before, MissionState after,
                    bool held_before, double v_before) {
    const auto& cfg = rig_.mission.config();
    const double v = rig_.mission.speed_setpoint();
    require(std::isfinite(v) && v >= cfg.speed_min_mps && v <= cfg.speed_max_mps);
    switch (c.kind) {
      case CommandKind::kConfirmEntrance:
        if (ok) require(before == MissionState::kAwaitOperator && !held_before &&
                        healthy_seen_ && after == MissionState::kApproach);
        else require(after == before);
        break;
      case CommandKind::kSetSpeed:
        if (ok) require(std::isfinite(c.value) && v == c.value && before != MissionState::kExit &&
                        before != MissionState::kHover && before != MissionState::kAbort);
        else require(v == v_before);
        break;
      case CommandKind::kHold:
        if (ok) require(!inside_tunnel(before));
        break;
      case CommandKind::kResume:
        if (ok) require(held_before || before == MissionState::kStuck);
        break;
      case CommandKind::kAbort:
        require(ok && after == MissionState::kAbort);
        break;
    }
  }

  static void check_transition(MissionState before, MissionState after) {
    if (before == MissionState::kAbort) require(after == MissionState::kAbort);
    if (before == MissionState::kHover)
      require(after == MissionState::kHover || after == MissionState::kAbort);
  }

  void check_reference() {
    const auto ref = rig_.server.reference(rig_.t);
    require(ref.p_world.allFinite() && ref.v_world.allFinite());
    require(ref.v_world.norm() <= 1.5 * rig_.mission.config().speed_max_mps);
  }

  MissionRig rig_;
  tunnelfly::transport::GroundPairing pairing_;
  std::map<std::pair<std::string, uint64_t>, CommandResult> first_results_;
  bool healthy_seen_ = true;  // the estimate's health as the mission last saw it (at a tick)
  uint64_t next_id_ = 0;
  int commands_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tunnelfly::log::set_level(tunnelfly::log::Level::kError);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  Harness harness;
  harness.run(in);
  return 0;
}
