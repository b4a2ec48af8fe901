#pragma once
// ArUco markers printed on the entrance face, as albedo textures. The marker images come from
// OpenCV's own dictionary (cv::aruco::drawMarker, OpenCV only inside the .cpp), so a detector sees
// exactly the codes it knows. Each marker maps onto its true world corners from World.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/math/types.h"

namespace tunnelfly::sim {

struct MarkerAppearance {
  double black_albedo = 0.04;
  double white_albedo = 0.90;
  double quiet_zone = 0.25;  // white margin, fraction of the marker side
};

class MarkerTexture {
 public:
  // corners per marker in ArUco order (image top-left, top-right, bottom-right, bottom-left as
  // seen from the front). Throws std::invalid_argument for an unknown dictionary name, an id
  // outside it, or a count mismatch.
  MarkerTexture(const std::string& dictionary, const std::vector<int>& ids,
                const std::vector<std::array<Vec3, 4>>& corners_world,
                const MarkerAppearance& appearance);

  // Albedo at a point on the entrance face if it lies on a marker or its quiet zone.
  std::optional<double> albedo(const Vec3& p_world) const;

  // The marker image (0 black .. 1 white), side = (bits + 2) * kTexelsPerBit, row-major.
  const std::vector<float>& image(int marker) const { return markers_[marker].texels; }
  int image_side() const { return side_texels_; }

  static constexpr int kTexelsPerBit = 8;

 private:
  struct Marker {
    Vec3 origin;          // top-left corner
    Vec3 axis_u, axis_v;  // top-left -> top-right, top-left -> bottom-left
    double len_u2 = 1.0, len_v2 = 1.0;
    std::vector<float> texels;
  };
  double sample(const Marker& m, double a, double b) const;
  std::vector<Marker> markers_;
  int side_texels_ = 0;
  MarkerAppearance appearance_;
};

}  // namespace tunnelfly::sim
