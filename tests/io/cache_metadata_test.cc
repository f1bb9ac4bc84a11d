#include "io/cache_metadata.h"

#include <gtest/gtest.h>

#include "io/cache_horizon.h"

namespace ssli::io {
namespace {

TEST(CacheMetadataTest, PlainPathGivesTheBytesOfEarlierCaches) {
  // Written by hand: the text every cache of `ssli cache` carried before.
  EXPECT_EQ(MetadataText(CacheMetadata(FrameMode::kRobust, "data/maps")),
            R"({"frame":"robust","map":"data/maps"})");
  EXPECT_EQ(MetadataText(CacheMetadata(FrameMode::kPaper, "")), R"({"frame":"paper","map":""})");
}

TEST(CacheMetadataTest, QuotesAndBackslashesInTheMapPathStayValidJson) {
  const std::string map = "maps/\"odd\"\\dir";
  const std::string text = MetadataText(CacheMetadata(FrameMode::kRobust, map));
  EXPECT_EQ(text, R"({"frame":"robust","map":"maps/\"odd\"\\dir"})");
  const nlohmann::json parsed = nlohmann::json::parse(text);
  EXPECT_EQ(parsed.at("map").get<std::string>(), map);
  // A cache of another horizon appends its key to this text: that needs an object.
  const std::string with_horizon = MetadataWithHorizon(text, Horizon{50, 60});
  EXPECT_EQ(nlohmann::json::parse(with_horizon).at("horizon").get<std::string>(), "50+60");
}

TEST(CacheMetadataTest, InvalidUtf8InTheMapPathIsReplacedNotThrown) {
  const std::string text = MetadataText(CacheMetadata(FrameMode::kRobust, "maps/\xff"));
  EXPECT_EQ(text, "{\"frame\":\"robust\",\"map\":\"maps/\xEF\xBF\xBD\"}");
  EXPECT_NO_THROW(nlohmann::json::parse(text));
}

}  // namespace
}  // namespace ssli::io
