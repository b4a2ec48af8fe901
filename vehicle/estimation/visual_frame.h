#pragma once
// The front end's features of one camera frame as the estimator takes them (VisualFrame):
// normalised coordinates, and the depth the registered depth image holds at each feature.
#include <vector>

#include "common/types/estimator.h"
#include "common/types/sensor.h"
#include "vehicle/estimation/feature_tracker.h"

namespace tunnelfly::estimation {

// Depth is looked up at the feature's pixel in the depth image (same optical centre and axes as
// the grey camera, possibly another resolution: the L515 registers depth to colour). A pixel on a
// depth edge (a neighbour more than 3 % nearer or farther) or without a return gives no depth.
// Throws std::invalid_argument if the two cameras are not registered (extrinsics differ by more
// than 1 mm or 1 mrad) or the depth buffer does not match its size.
VisualFrame make_visual_frame(const std::vector<TrackedFeature>& features, int tracked,
                              const GreyFrame& grey, const DepthFrame& depth);

}  // namespace tunnelfly::estimation
