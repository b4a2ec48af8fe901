// The map watchdog: inside the tunnel the operator is told when the planner's map stops updating
// (no depth frames, a stalled mapping worker) and when it updates again. The watchdog only warns:
// the stop itself needs no extra rule, because planning never flies beyond the known map (the
// governor's stopping length must fit the known centre line, and RECOVER brakes on the executing
// path when it runs out), so a frozen map slows and stops the vehicle by itself.
#include "common/text/number_format.h"
#include "vehicle/mission/mission.h"

namespace tunnelfly::mission {

void Mission::check_map_age(const MissionInputs& in) {
  const bool inside = state_ == MissionState::kInTunnel || state_ == MissionState::kRecover;
  const bool stale = inside && in.map_age_s > config_.map_stale_s;
  if (stale == map_stale_) return;
  if (!stale && !inside) {  // left the tunnel while stale: nothing more to report
    map_stale_ = false;
    return;
  }
  map_stale_ = stale;
  if (stale) {
    map_stale_since_s_ = in.t_s - in.map_age_s;
    ++stats_.map_stale_warnings;
    event(MissionEvent::Kind::kWarning, in.t_s,
          "map not updated for " + text::significant3(in.map_age_s) +
              " s (no depth frames or mapping stalled): the known horizon stops growing, the "
              "governor slows the vehicle and it stops on the last known path if this lasts");
    return;
  }
  event(MissionEvent::Kind::kInfo, in.t_s,
        "map updating again after " + text::significant3(in.t_s - map_stale_since_s_) + " s");
}

}  // namespace tunnelfly::mission
