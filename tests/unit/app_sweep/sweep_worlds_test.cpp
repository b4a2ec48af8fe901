#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "vehicle/app/sweep/sweep_worlds.h"

namespace tunnelfly::app {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tunnelfly_sweep_worlds_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(SweepWorlds, FolderListsYamlFilesSortedByName) {
  const fs::path dir = fresh_dir("sorted");
  const std::vector<SweepWorld> gen = generated_worlds(3, 11);
  write(dir / "c_world.yaml", gen[0].yaml);
  write(dir / "a_world.yaml", gen[1].yaml);
  write(dir / "b_world.yaml", gen[2].yaml);
  write(dir / "notes.txt", "not a world");
  const std::vector<SweepWorld> worlds = folder_worlds(dir.string());
  ASSERT_EQ(worlds.size(), 3u);
  EXPECT_EQ(worlds[0].label, "a_world");
  EXPECT_EQ(worlds[1].label, "b_world");
  EXPECT_EQ(worlds[2].label, "c_world");
  EXPECT_EQ(worlds[0].yaml, gen[1].yaml);  // the exact text
  EXPECT_EQ(worlds[0].spec.name, gen[1].spec.name);
}

TEST(SweepWorlds, FolderWithoutYamlIsRefusedNamingIt) {
  const fs::path dir = fresh_dir("empty");
  write(dir / "notes.txt", "not a world");
  try {
    folder_worlds(dir.string());
    FAIL() << "accepted a folder without worlds";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no *.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(folder_worlds((dir / "missing").string()), std::invalid_argument);
}

TEST(SweepWorlds, NamedWorldKeepsTheBuiltInText) {
  const SweepWorld w = named_world("curved_2");
  EXPECT_EQ(w.label, "curved_2");
  EXPECT_NE(w.yaml.find("name: curved_2"), std::string::npos);
  EXPECT_EQ(w.spec.name, "curved_2");
  EXPECT_THROW(named_world("no_such_world"), std::invalid_argument);
}

TEST(SweepWorlds, GeneratedWorldsAreLabelledByName) {
  const std::vector<SweepWorld> worlds = generated_worlds(2, 77);
  ASSERT_EQ(worlds.size(), 2u);
  EXPECT_EQ(worlds[0].label, "gen_77_0");
  EXPECT_EQ(worlds[1].label, "gen_77_1");
}

}  // namespace
}  // namespace tunnelfly::app
