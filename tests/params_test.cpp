// The one parameter table (core/params.h): names the CLI and the page share, range checks with messages that
// say what is allowed, JSON round trips, and that a parameter reaches its stage (the fixed ring radius).
#include <gtest/gtest.h>

#include <cctype>
#include <set>

#include "core/cut.h"
#include "core/params.h"
#include "core/ring.h"
#include "support/shapes.h"

namespace {

std::string camelCase(const std::string& kebab) {
  std::string out;
  bool upper = false;
  for (char c : kebab) {
    if (c == '-') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

TEST(Params, TableNamesAreUniqueAndTheJsNamesAreTheCliNamesInCamelCase) {
  std::set<std::string> cli, js;
  for (const sky::ParamInfo& info : sky::paramTable()) {
    EXPECT_TRUE(cli.insert(info.cliName).second) << info.cliName;
    EXPECT_TRUE(js.insert(info.jsName).second) << info.jsName;
    EXPECT_EQ(info.jsName, camelCase(info.cliName));
    EXPECT_FALSE(info.help.empty()) << info.cliName;
    EXPECT_EQ(info.help.back(), '.') << info.cliName << ": one sentence";
  }
  // The names DESIGN.md's browser contract and issue 7 list.
  for (const char* name : {"up", "cut", "tolerance", "pieces", "height", "paperGsm", "frameGPerM", "fuelG", "tHot",
                           "tAmbient", "margin", "sheet", "page", "tabMm", "preset"})
    EXPECT_TRUE(js.count(name)) << name;
}

TEST(Params, OutOfRangeValuesAreErrorsThatSayWhatIsAllowed) {
  sky::DesignParams params;
  auto error = sky::setParam(params, "ring-radius", "5");
  ASSERT_TRUE(error);
  EXPECT_NE(error->message.find("ring-radius"), std::string::npos) << error->message;
  EXPECT_NE(error->message.find("0.01 to 2"), std::string::npos) << error->message;
  EXPECT_FALSE(params.ring.fixedRadius);
  EXPECT_TRUE(sky::setParam(params, "cut", "0.99"));
  EXPECT_TRUE(sky::setParam(params, "fuelG", "heavy"));
  EXPECT_TRUE(sky::setParam(params, "no-such-thing", "1"));
}

TEST(Params, JsonRoundTripKeepsEveryValue) {
  sky::DesignParams params;
  ASSERT_FALSE(sky::setParamsFromJson(params, {{"preset", "lin2014"}, {"ringRadius", 0.3}, {"cut", 0.2},
                                               {"fuelG", 40}, {"sheet", "a3"}}));
  EXPECT_EQ(params.materials.paperGsm, 60);  // from the preset
  EXPECT_EQ(params.materials.fuelG, 40);     // edited after it
  ASSERT_TRUE(params.ring.fixedRadius);
  EXPECT_EQ(*params.ring.fixedRadius, 0.3);
  nlohmann::json written = sky::paramsToJson(params);
  sky::DesignParams back;
  ASSERT_FALSE(sky::setParamsFromJson(back, written));
  EXPECT_EQ(sky::paramsToJson(back), written);
  EXPECT_EQ(written["ringRadius"], 0.3);
  ASSERT_FALSE(sky::setParam(back, "ringRadius", "auto"));
  EXPECT_FALSE(back.ring.fixedRadius);
  EXPECT_EQ(sky::paramsToJson(back)["ringRadius"], "auto");

  // All or nothing: one bad key leaves the parameters as they were.
  sky::DesignParams before = back;
  EXPECT_TRUE(sky::setParamsFromJson(back, {{"fuelG", 30}, {"margin", -1}}));
  EXPECT_EQ(sky::paramsToJson(back), sky::paramsToJson(before));
}

// A sphere of radius 0.5 cut at 10% has an opening of radius 0.3; with ringRadius 0.35 the ring is that size
// (centred on the opening) and every target lies on it.
TEST(Params, FixedRingRadiusReachesTheRing) {
  sky::DesignParams params;
  ASSERT_FALSE(sky::setParam(params, "ring-radius", "0.35"));
  sky::Mesh sphere = skytest::icosphere(0.5, 4);
  sky::CutParams cut;
  cut.heightFraction = 0.1;
  auto opened = sky::cutOpen(sphere, cut);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  auto fitted = sky::fitRing(opened->surface, opened->opening, sky::RingParams{});
  auto fixed = sky::fitRing(opened->surface, opened->opening, params.ring);
  ASSERT_TRUE(fitted.ok() && fixed.ok());
  EXPECT_NEAR(fitted->radius, 0.3, 0.005);
  EXPECT_DOUBLE_EQ(fixed->radius, 0.35);
  EXPECT_NEAR((fixed->centre - fitted->centre).norm(), 0, 1e-3);
  for (const sky::Vec3& target : fixed->targets)
    EXPECT_NEAR((target - fixed->centre).norm(), 0.35, 1e-9);
}

}  // namespace
