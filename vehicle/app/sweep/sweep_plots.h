#pragma once
// The sweep's pictures, in the style of the paper's figures, as static SVG files and one HTML page
// that shows them (no script, no network: open DIR/index.html in any browser):
// - rmse_by_speed.svg (Fig. 5): per axis a box plot of the tunnel flights' RMSE per speed beside
//   the open-air flights', the tunnel-minus-open medians as a green line, and the recommended
//   range (speed_range.h) framed in orange; a fourth panel of the minimum tracked features when
//   the estimator counted them.
// - fail_rate.svg (Table I): fail rate per speed as bars, the paper's straight-tunnel figures as
//   markers.
#include <string>
#include <vector>

#include "vehicle/app/sweep/sweep_runner.h"

namespace tunnelfly::app {

// Writes dir/rmse_by_speed.svg, dir/fail_rate.svg and dir/index.html (dir is created). Tunnel
// flights: those not in open_world (all when open_world is empty).
void write_sweep_plots(const std::string& dir, const std::vector<SweepFlight>& flights,
                       const std::string& tunnel_world, const std::string& open_world);

}  // namespace tunnelfly::app
