// [map] holes and survey_heading_deg through load_map_config: keep-out rings
// checked against the workspace with errors that name the key, the hole and
// the vertex; the survey heading given or taken from the long axis.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cov/common/toml_table.hpp"
#include "map_config.hpp"

namespace cov::test {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const char *kBox = "workspace = [[0.0, 0.0], [300.0, 0.0], [300.0, 200.0], [0.0, 200.0]]\n";

MapDaemonConfig load(const std::string &map_extra) {
    return load_map_config(parse_toml_string("[map]\n" + map_extra), "");
}

std::string error_of(const std::string &map_extra) {
    try {
        load(map_extra);
    } catch (const ConfigError &e) {
        return e.what();
    }
    return "";
}

// GIVEN the default box with two holes WHEN loaded THEN both are kept in order.
TEST(MapConfig, HolesAreReadInOrder) {
    const MapDaemonConfig c =
        load(std::string(kBox) + "holes = [[[50, 20], [62, 20], [62, 34], [50, 34]],\n"
                                 "         [[100.5, 100], [120, 100], [110, 120]]]\n");
    ASSERT_EQ(c.core.holes_xy_m.size(), 2u);
    EXPECT_EQ(c.core.holes_xy_m[0], (std::vector<double>{50, 20, 62, 20, 62, 34, 50, 34}));
    EXPECT_EQ(c.core.holes_xy_m[1], (std::vector<double>{100.5, 100, 120, 100, 110, 120}));
}

// GIVEN holes that are malformed or not keep-out WHEN loaded THEN each error
// names [map] holes, the hole's index and (where there is one) the vertex.
TEST(MapConfig, BadHolesNameTheHoleAndTheVertex) {
    const std::string ok = "[[10, 10], [20, 10], [20, 20]]";
    struct Case {
        std::string holes, want;
    } cases[] = {
        {"[" + ok + ", [[1, 1], [2, 1], [2]]]", "hole 1 vertex 2 is not a pair"},
        {"[" + ok + ", [[1, 1], [2, 1], [2, \"x\"]]]", "hole 1 vertex 2 is not numeric"},
        {"[[[1, 1], [2, 1]]]", "hole 0 needs at least 3 vertices"},
        {"[[[1, 1], [2, 2], [3, 3]]]", "hole 0 has zero area"},
        {"[[[290, 10], [310, 10], [295, 20]]]", "hole 0 vertex 1"},         // out of the box
        {"[" + ok + ", [[15, 5], [30, 15], [15, 25]]]", "hole 1 vertex 2"}, // edge 2 across hole 0
        {"[" + ok + ", [[5, 5], [40, 5], [40, 40], [5, 40]]]", "hole 1 vertex 0"}, // around it
        {"7", "expected an array of polygons"},
    };
    // AND without a workspace a hole is checked against covmap's default, the grid
    const std::string beyond = error_of("holes = [[[340, 10], [360, 10], [345, 20]]]\n");
    EXPECT_NE(beyond.find("hole 0 vertex 1"), std::string::npos) << beyond;
    for (const Case &k : cases) {
        const std::string e = error_of(std::string(kBox) + "holes = " + k.holes + "\n");
        EXPECT_NE(e.find("[map] holes"), std::string::npos) << k.holes << " -> " << e;
        EXPECT_NE(e.find(k.want), std::string::npos) << k.holes << " -> " << e;
    }
}

// GIVEN no survey_heading_deg WHEN the heading is resolved THEN it is the long
// axis: east for the 300 m x 200 m box, north for a 200 m x 300 m one, and the
// grid's for covmap's default workspace; GIVEN 37 THEN 37 deg; 400 is refused.
TEST(MapConfig, SurveyHeadingIsGivenOrTheLongAxis) {
    EXPECT_NEAR(survey_heading_rad(load(kBox).core), 90 * kDeg, 1e-12);
    EXPECT_NEAR(
        survey_heading_rad(load("workspace = [[0, 0], [200, 0], [200, 300], [0, 300]]\n").core),
        0.0, 1e-12);
    const MapDaemonConfig grid = load("width_m = 100.0\nheight_m = 300.0\n");
    EXPECT_NEAR(survey_heading_rad(grid.core), 0.0, 1e-12);
    const MapDaemonConfig given = load(std::string(kBox) + "survey_heading_deg = 37\n");
    EXPECT_EQ(given.core.survey_heading_deg, 37.0);
    EXPECT_NEAR(survey_heading_rad(given.core), 37 * kDeg, 1e-12);
    const std::string e = error_of(std::string(kBox) + "survey_heading_deg = 400\n");
    EXPECT_NE(e.find("survey_heading_deg"), std::string::npos) << e;
}

} // namespace
} // namespace cov::test
