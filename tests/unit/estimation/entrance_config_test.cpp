#include "vehicle/estimation/entrance_config.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "common/types/aruco_dictionaries.h"
#include "vehicle/estimation/entrance_localizer.h"

namespace tunnelfly::estimation {
namespace {

std::string error_of(const EntranceLocalizerConfig& config) {
  try {
    validate(config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EntranceConfig, DeclaresEveryKeyUnderEstimationEntrance) {
  ParamSet params;
  EntranceLocalizerConfig config;  // its member initialisers are the defaults
  declare_params(params, config);
  EXPECT_DOUBLE_EQ(params.get("estimation.entrance.min_detections"), 5);
  EXPECT_GE(params.specs().size(), 25u);
  for (const auto& spec : params.specs()) {
    EXPECT_EQ(spec.key.rfind("estimation.entrance.", 0), 0u) << spec.key;
    EXPECT_FALSE(spec.description.empty()) << spec.key;
    EXPECT_FALSE(spec.unit.empty()) << spec.key;
  }
  EXPECT_EQ(params.get("estimation.entrance.expected_id_2"), 2.0);
  params.set("estimation.entrance.expected_id_2", 7);
  EXPECT_EQ(config.expected_ids[2], 7);
  EXPECT_EQ(params.get("estimation.entrance.corner_refinement"), 1.0);  // CORNER_REFINE_SUBPIX
  EXPECT_NO_THROW(validate(config));
}

TEST(EntranceConfig, ValidateNamesTheKeyAndValue) {
  EntranceLocalizerConfig config;
  config.expected_ids = {0, 1, 1, 3};
  EXPECT_EQ(error_of(config), "estimation.entrance.expected_id_2 = 1 is listed twice");
  config.expected_ids = {0, 1, 2, 50};
  EXPECT_EQ(error_of(config),
            "estimation.entrance.expected_id_3 = 50 is outside the dictionary (0..49)");
  config = EntranceLocalizerConfig{};
  config.lift.min_depth_m = 10.0;
  EXPECT_EQ(error_of(config),
            "estimation.entrance.lift.min_depth = 10 must be < estimation.entrance.lift.max_depth "
            "= 9");
  config = EntranceLocalizerConfig{};
  config.max_frames = 3;
  EXPECT_EQ(error_of(config),
            "estimation.entrance.min_detections = 5 must be <= estimation.entrance.max_frames = 3");
  EXPECT_THROW(EntranceLocalizer{config}, std::invalid_argument);
}

TEST(EntranceConfig, DictionaryNames) {
  EXPECT_EQ(dictionary_from_name("DICT_4X4_50"), 0);
  EXPECT_EQ(dictionary_size(dictionary_from_name("DICT_4X4_50")), 50);
  EXPECT_EQ(dictionary_size(dictionary_from_name("DICT_6X6_250")), 250);
  try {
    dictionary_from_name("DICT_9X9_1");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DICT_9X9_1"), std::string::npos);
  }
  EXPECT_THROW(dictionary_size(99), std::invalid_argument);
}

// The one dictionary table (common/types/aruco_dictionaries.h) agrees with OpenCV: each entry's
// enum value names a dictionary of that many markers, and names resolve to it.
TEST(EntranceConfig, TheSharedDictionaryTableIsOpenCvs) {
  for (const ArucoDictionary& d : kArucoDictionaries) {
    EXPECT_EQ(dictionary_size(d.opencv_id), d.markers) << d.name;
    EXPECT_EQ(dictionary_from_name(std::string(d.name)), d.opencv_id) << d.name;
  }
}

}  // namespace
}  // namespace tunnelfly::estimation
