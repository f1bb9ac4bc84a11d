// MapCatalog (io/map_catalog.h): per-city lookup in a map directory by the
// SUMO name and by the Argoverse v1 release name, and the city check of a
// single --map file.
#include "io/map_catalog.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/vector_map.h"

namespace ssli::io {
namespace {

using ::testing::HasSubstr;

std::string TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("ssli_map_catalog_" + std::to_string(::getpid())) /
                                    info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// One lane of id `lane_id` from (0,0) to (10,0); city left empty so the
// file name (or nothing) gives it.
void WriteOneLaneMap(const std::string& path, int64_t lane_id) {
  VectorMap map;
  Lane lane;
  lane.id = lane_id;
  lane.centerline = {{0, 0}, {10, 0}};
  map.AddLane(lane);
  std::string error;
  ASSERT_TRUE(WriteVectorMapXml(map, path, &error)) << error;
}

TEST(MapCatalogTest, FindsArgoverseReleaseNamesAndIgnoresSideFiles) {
  const std::string dir = TestDir();
  WriteOneLaneMap(dir + "/pruned_argoverse_MIA_10316_vector_map.xml", 1);
  WriteOneLaneMap(dir + "/pruned_argoverse_PIT_10314_vector_map.xml", 2);
  std::ofstream(dir + "/MIA_10316_tableidx_to_laneid_map.json") << "{}";
  std::ofstream(dir + "/MIA_10316_halluc_bbox_table.npy") << "not a map";
  MapCatalog maps;
  std::string error;
  ASSERT_TRUE(maps.Open(dir, &error)) << error;
  const VectorMap* mia = nullptr;
  const VectorMap* pit = nullptr;
  ASSERT_TRUE(maps.ForCity("MIA", &mia, &error)) << error;
  ASSERT_TRUE(maps.ForCity("PIT", &pit, &error)) << error;
  EXPECT_EQ(mia->lane(0).id, 1);
  EXPECT_EQ(mia->city, "MIA");
  EXPECT_EQ(pit->lane(0).id, 2);
  EXPECT_EQ(pit->city, "PIT");
}

TEST(MapCatalogTest, PlainCityNameWinsOverReleaseName) {
  const std::string dir = TestDir();
  WriteOneLaneMap(dir + "/pruned_argoverse_MIA_10316_vector_map.xml", 1);
  WriteOneLaneMap(dir + "/MIA.xml", 7);
  MapCatalog maps;
  std::string error;
  ASSERT_TRUE(maps.Open(dir, &error)) << error;
  const VectorMap* map = nullptr;
  ASSERT_TRUE(maps.ForCity("MIA", &map, &error)) << error;
  EXPECT_EQ(map->lane(0).id, 7);
}

TEST(MapCatalogTest, MissingCityNamesBothFileNamesTried) {
  const std::string dir = TestDir();
  WriteOneLaneMap(dir + "/pruned_argoverse_MIA_10316_vector_map.xml", 1);
  MapCatalog maps;
  std::string error;
  ASSERT_TRUE(maps.Open(dir, &error)) << error;
  const VectorMap* map = nullptr;
  EXPECT_FALSE(maps.ForCity("PIT", &map, &error));
  EXPECT_EQ(map, nullptr);
  EXPECT_THAT(error, HasSubstr("no map for city 'PIT'"));
  EXPECT_THAT(error, HasSubstr("PIT.xml"));
  EXPECT_THAT(error, HasSubstr("pruned_argoverse_PIT_<id>_vector_map.xml"));
}

TEST(MapCatalogTest, TwoReleaseMapsOfOneCityAreAnError) {
  const std::string dir = TestDir();
  WriteOneLaneMap(dir + "/pruned_argoverse_MIA_10316_vector_map.xml", 1);
  WriteOneLaneMap(dir + "/pruned_argoverse_MIA_99_vector_map.xml", 2);
  MapCatalog maps;
  std::string error;
  ASSERT_TRUE(maps.Open(dir, &error)) << error;
  const VectorMap* map = nullptr;
  EXPECT_FALSE(maps.ForCity("MIA", &map, &error));
  EXPECT_THAT(error, HasSubstr("several maps for city 'MIA'"));
}

TEST(MapCatalogTest, SingleReleaseFileRefusesScenesOfAnotherCity) {
  const std::string path = TestDir() + "/pruned_argoverse_PIT_10314_vector_map.xml";
  WriteOneLaneMap(path, 3);
  MapCatalog maps;
  std::string error;
  ASSERT_TRUE(maps.Open(path, &error)) << error;
  const VectorMap* map = nullptr;
  ASSERT_TRUE(maps.ForCity("PIT", &map, &error)) << error;
  EXPECT_EQ(map->lane(0).id, 3);
  EXPECT_FALSE(maps.ForCity("MIA", &map, &error));
  EXPECT_EQ(map, nullptr);
  EXPECT_THAT(error, HasSubstr("this map is for city 'PIT', the scene's CITY_NAME is 'MIA'"));
}

TEST(MapCatalogTest, SingleFileCityFromRootAttribute) {
  const std::string path = TestDir() + "/grid.xml";
  VectorMap grid;
  grid.city = "SUMO_GRID";
  Lane lane;
  lane.id = 5;
  lane.centerline = {{0, 0}, {0, 10}};
  grid.AddLane(lane);
  std::string error;
  ASSERT_TRUE(WriteVectorMapXml(grid, path, &error)) << error;
  MapCatalog maps;
  ASSERT_TRUE(maps.Open(path, &error)) << error;
  const VectorMap* map = nullptr;
  EXPECT_TRUE(maps.ForCity("SUMO_GRID", &map, &error)) << error;
  EXPECT_FALSE(maps.ForCity("SUMO_ARTERIAL", &map, &error));
  EXPECT_THAT(error, HasSubstr("for city 'SUMO_GRID'"));
}

TEST(MapCatalogTest, SingleFileWithoutCityServesEveryScene) {
  const std::string path = TestDir() + "/anonymous.xml";
  WriteOneLaneMap(path, 4);
  MapCatalog maps;
  std::string error;
  ASSERT_TRUE(maps.Open(path, &error)) << error;
  const VectorMap* map = nullptr;
  EXPECT_TRUE(maps.ForCity("MIA", &map, &error)) << error;
  EXPECT_TRUE(maps.ForCity("PIT", &map, &error)) << error;
  EXPECT_EQ(map->lane(0).id, 4);
}

}  // namespace
}  // namespace ssli::io
