#pragma once
// Physical limits of a world file, in one place (documented in vehicle/sim/worlds/README.md,
// "Limits"). The validator checks every number against them BEFORE any geometry is built: the
// geometry code (spline, resampling, the O(n^2) self-intersection test) is only correct and only
// bounded in time and memory inside them. Each bound says why it is where it is.
#include <cstddef>

namespace tunnelfly::sim::limits {

// Section: a vehicle of this class (rotor tip to tip 0.32 m) cannot enter anything narrower than
// 0.3 m; above 5 m the walls are out of reach of the tunnel aerodynamics (they act within about one
// rotor span) and of the planner's assumptions: use cross_section none for a broad area.
inline constexpr double kMinSizeM = 0.3, kMaxSizeM = 5.0;
// 1 mm sheet-metal duct to 1 m of concrete or rock; a thicker wall changes nothing inside.
inline constexpr double kMinWallM = 0.001, kMaxWallM = 1.0;
// Every coordinate (centre line, start) within a 1 km site around the origin.
inline constexpr double kMaxCoordinateM = 1000.0;
// Centre-line polyline length: a battery's worth of slow tunnel flight (100 m at 0.3 m/s is
// ~5.5 min); it also bounds the 1 cm axis resampling (10^4 samples) and the self-intersection test.
inline constexpr double kMaxLengthM = 100.0;
// A point every 5 cm over the longest tunnel (the generator writes one every <= 0.15 m).
inline constexpr std::size_t kMaxCenterlinePoints = 2000;
// The start sees the entrance markers: within ~2x the depth camera's 9 m range of the entrance.
inline constexpr double kMaxStartDistanceM = 20.0;
// Marker side: below 2 cm a 4x4 marker's cells are under a pixel at 1 m; the face is 2 m wide.
inline constexpr double kMinMarkerSideM = 0.02, kMaxMarkerSideM = 0.5;
inline constexpr double kMaxAbsYawDeg = 360.0;
inline constexpr std::size_t kMaxNameChars = 100;  // a label in logs, summaries and file names
inline constexpr std::size_t kMaxPlainWalls = 16;  // plain_walls ranges in one world
// Wind gusts (wind.*): 5 m/s of gust spread is a strong gale's, far past what a 1.2 kg quadrotor
// flies in; the correlation length spans a room (0.1 m) to the low-altitude Dryden scales (1 km);
// the advection speed a fresh breeze (30 m/s is beyond any flyable wind).
inline constexpr double kMaxGustStdMps = 5.0, kMinGustLengthM = 0.1, kMaxGustLengthM = 1000.0,
                        kMaxWindAdvectionMps = 30.0;

}  // namespace tunnelfly::sim::limits
