#pragma once
// The predefined ArUco and AprilTag dictionaries of OpenCV (cv::aruco::PREDEFINED_DICTIONARY_NAME):
// name, OpenCV's enum value and number of markers. One table for the three places that need it:
// world files (their marker ids must exist), the simulated marker texture and the onboard detector.
// No OpenCV here: the values are OpenCV's enum values, checked against it (static_assert) where
// OpenCV is included (vehicle/estimation/entrance_config.cpp).
#include <array>
#include <string_view>

namespace tunnelfly {

struct ArucoDictionary {
  std::string_view name;  // as in a world file, e.g. "DICT_4X4_50"
  int opencv_id;          // cv::aruco::PREDEFINED_DICTIONARY_NAME value
  int markers;            // ids 0 .. markers - 1 exist
};

inline constexpr std::array<ArucoDictionary, 21> kArucoDictionaries = {{
    {"DICT_4X4_50", 0, 50},           {"DICT_4X4_100", 1, 100},
    {"DICT_4X4_250", 2, 250},         {"DICT_4X4_1000", 3, 1000},
    {"DICT_5X5_50", 4, 50},           {"DICT_5X5_100", 5, 100},
    {"DICT_5X5_250", 6, 250},         {"DICT_5X5_1000", 7, 1000},
    {"DICT_6X6_50", 8, 50},           {"DICT_6X6_100", 9, 100},
    {"DICT_6X6_250", 10, 250},        {"DICT_6X6_1000", 11, 1000},
    {"DICT_7X7_50", 12, 50},          {"DICT_7X7_100", 13, 100},
    {"DICT_7X7_250", 14, 250},        {"DICT_7X7_1000", 15, 1000},
    {"DICT_ARUCO_ORIGINAL", 16, 1024}, {"DICT_APRILTAG_16h5", 17, 30},
    {"DICT_APRILTAG_25h9", 18, 35},   {"DICT_APRILTAG_36h10", 19, 2320},
    {"DICT_APRILTAG_36h11", 20, 587},
}};

// nullptr for a name or an id that is not in the table.
constexpr const ArucoDictionary* find_aruco_dictionary(std::string_view name) {
  for (const ArucoDictionary& d : kArucoDictionaries) {
    if (d.name == name) return &d;
  }
  return nullptr;
}
constexpr const ArucoDictionary* find_aruco_dictionary(int opencv_id) {
  for (const ArucoDictionary& d : kArucoDictionaries) {
    if (d.opencv_id == opencv_id) return &d;
  }
  return nullptr;
}

}  // namespace tunnelfly
