// test_polygon.cpp — libcov/src/polygon.c through libcov/polygon.h: the
// workspace polygon, holes, and rasterised regions (cell counts, tile classes).
#include "support.hpp"

using namespace covtest;

namespace {

Workspace ws_from(const std::vector<double> &xy) {
    cov_workspace_t *w = nullptr;
    EXPECT_EQ(cov_workspace_create(xy.data(), xy.size() / 2, &w), COV_OK);
    return Workspace(w);
}

Region region_of(const cov_grid_config_t &cfg, const cov_workspace_t *w) {
    cov_region_t *r = nullptr;
    EXPECT_EQ(cov_region_create(&cfg, w, &r), COV_OK);
    return Region(r);
}

// Brute-force count of cells whose centre is inside.
size_t brute_count(const cov_grid_config_t &cfg, const cov_workspace_t *w, const cov_region_t *r,
                   std::string *mismatch) {
    size_t n = 0;
    for (int32_t iy = 0; iy < cfg.height_cells; iy++)
        for (int32_t ix = 0; ix < cfg.width_cells; ix++) {
            const double x = cfg.origin_x_m + (ix + 0.5) * cfg.cell_m,
                         y = cfg.origin_y_m + (iy + 0.5) * cfg.cell_m;
            const int in = cov_workspace_contains(w, x, y);
            n += (size_t)in;
            if (in != cov_region_contains_cell(r, ix, iy) && mismatch && mismatch->empty())
                *mismatch = "cell (" + std::to_string(ix) + "," + std::to_string(iy) + ")";
        }
    return n;
}

// GIVEN a 10 m x 6 m rectangle on a 0.5 m grid, aligned with cell edges
// WHEN rasterised THEN exactly 20 x 12 = 240 cells, matching contains().
TEST(Region, RectangleCellCount) {
    const cov_grid_config_t cfg = grid_config(0.0, 0.0, 0.5, 100, 80, default_levels(4));
    Workspace w = ws_from({5.0, 5.0, 15.0, 5.0, 15.0, 11.0, 5.0, 11.0});
    EXPECT_DOUBLE_EQ(cov_workspace_area_m2(w.get()), 60.0);
    Region r = region_of(cfg, w.get());
    EXPECT_EQ(cov_region_cells(r.get()), 240u);
    std::string mm;
    EXPECT_EQ(brute_count(cfg, w.get(), r.get(), &mm), 240u);
    EXPECT_TRUE(mm.empty()) << "region and contains() disagree at " << mm;
    EXPECT_TRUE(cov_region_contains_cell(r.get(), 10, 10));
    EXPECT_FALSE(cov_region_contains_cell(r.get(), 9, 10));
    EXPECT_FALSE(cov_region_contains_cell(r.get(), -1, 10));
    double x0, y0, x1, y1;
    cov_workspace_bounds(w.get(), &x0, &y0, &x1, &y1);
    EXPECT_EQ(x0, 5.0);
    EXPECT_EQ(y1, 11.0);
}

// GIVEN a right triangle with legs of 20 cells (clockwise vertex order)
// WHEN rasterised THEN the count of centres strictly below the hypotenuse:
//      for row j (centre y = j + 0.5) the centres x = i + 0.5 < 20 - (j + 0.5),
//      i.e. 20 - j - 1 + (j < 20 ? 0 : 0) cells -> sum_{j=0}^{19} (19 - j) = 190,
//      plus none on the edge (centres never fall on x + y = 20 exactly).
TEST(Region, TriangleCellCount) {
    const cov_grid_config_t cfg = grid_config(0.0, 0.0, 1.0, 40, 40, default_levels(4));
    Workspace w = ws_from({0.0, 0.0, 0.0, 20.0, 20.0, 0.0}); // clockwise
    EXPECT_DOUBLE_EQ(cov_workspace_area_m2(w.get()), 200.0);
    Region r = region_of(cfg, w.get());
    // centre (i+.5, j+.5) inside iff i + j + 1 < 20 -> i + j <= 18: sum_{j=0}^{18} (19 - j) = 190
    EXPECT_EQ(cov_region_cells(r.get()), 190u);
    std::string mm;
    EXPECT_EQ(brute_count(cfg, w.get(), r.get(), &mm), 190u);
    EXPECT_TRUE(mm.empty()) << mm;
}

// GIVEN a workspace with a keep-out hole WHEN rasterised THEN the hole's
// cells are excluded, and the area is outer minus hole.
TEST(Region, HoleExcluded) {
    const cov_grid_config_t cfg = grid_config(0.0, 0.0, 0.5, 120, 120, default_levels(4));
    Workspace w = ws_from({1.0, 1.0, 51.0, 1.0, 51.0, 51.0, 1.0, 51.0}); // 100 x 100 cells
    const std::vector<double> hole = {11.0, 11.0, 21.0, 11.0,
                                      21.0, 16.0, 11.0, 16.0}; // 20 x 10 cells
    ASSERT_EQ(cov_workspace_add_hole(w.get(), hole.data(), 4), COV_OK);
    EXPECT_DOUBLE_EQ(cov_workspace_area_m2(w.get()), 2500.0 - 50.0);
    EXPECT_FALSE(cov_workspace_contains(w.get(), 15.0, 13.0));
    EXPECT_TRUE(cov_workspace_contains(w.get(), 25.0, 13.0));
    Region r = region_of(cfg, w.get());
    EXPECT_EQ(cov_region_cells(r.get()), 10000u - 200u);
    std::string mm;
    EXPECT_EQ(brute_count(cfg, w.get(), r.get(), &mm), 9800u);
    EXPECT_TRUE(mm.empty()) << mm;
    // tile classes: tile (1,1) covers cells 32..63 -> x in [16, 32) m, inside the outer ring and
    // crossing the hole's east part -> partial; tile (2,2) = [32,48) m fully inside -> full
    const uint64_t *mask = nullptr;
    EXPECT_EQ(cov_region_tile(r.get(), 2, 2, &mask), COV_TILE_FULL);
    EXPECT_EQ(cov_region_tile(r.get(), 0, 0, &mask), COV_TILE_PARTIAL);
    ASSERT_NE(mask, nullptr);
    EXPECT_EQ(cov_region_tile(r.get(), 3, 3, &mask),
              COV_TILE_PARTIAL); // cells 96..119, inside up to 101
    EXPECT_EQ(cov_region_tile(r.get(), 9, 9, nullptr), COV_TILE_OUT);
}

// GIVEN random polygons (random star-shaped rings) and grids WHEN rasterised
// THEN the region's cell count and membership equal the brute-force centre test.
TEST(Region, RandomPolygonsMatchBruteForce) {
    std::mt19937_64 rng(0x9011);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int it = 0; it < 30; it++) {
        const cov_grid_config_t cfg =
            grid_config(-20.0 + 10 * u(rng), -15.0, 0.25 + u(rng), 90, 70, default_levels(4));
        const int n = 3 + (int)(rng() % 12);
        std::vector<double> xy;
        const double cx = 10 * u(rng), cy = 10 * u(rng);
        for (int i = 0; i < n; i++) {
            const double a = 2 * M_PI * (i + 0.8 * u(rng)) / n, rr = 5 + 40 * u(rng);
            xy.push_back(cx + rr * std::cos(a));
            xy.push_back(cy + rr * std::sin(a));
        }
        Workspace w = ws_from(xy);
        Region r = region_of(cfg, w.get());
        std::string mm;
        EXPECT_EQ(cov_region_cells(r.get()), brute_count(cfg, w.get(), r.get(), &mm))
            << "polygon " << it;
        EXPECT_TRUE(mm.empty()) << "polygon " << it << " at " << mm;
    }
}

// GIVEN bad polygons WHEN created / added as holes THEN COV_EINVAL and the
// workspace is unchanged.
TEST(Workspace, RejectsBadPolygons) {
    cov_workspace_t *w = reinterpret_cast<cov_workspace_t *>(0x1);
    const std::vector<double> two = {0, 0, 1, 1};
    const std::vector<double> line = {0, 0, 1, 1, 2, 2};
    const std::vector<double> nan = {0, 0, NAN, 1, 2, 0};
    const std::vector<double> inf = {0, 0, 1, INFINITY, 2, 0};
    EXPECT_EQ(cov_workspace_create(two.data(), 2, &w), COV_EINVAL);
    EXPECT_EQ(cov_workspace_create(line.data(), 3, &w), COV_EINVAL) << "zero area";
    EXPECT_EQ(cov_workspace_create(nan.data(), 3, &w), COV_EINVAL);
    EXPECT_EQ(cov_workspace_create(inf.data(), 3, &w), COV_EINVAL);
    EXPECT_EQ(cov_workspace_create(nullptr, 3, &w), COV_EINVAL);
    EXPECT_EQ(w, reinterpret_cast<cov_workspace_t *>(0x1));
    std::vector<double> big(2 * (COV_WORKSPACE_MAX_VERTICES + 1));
    for (size_t i = 0; i < big.size() / 2; i++) {
        big[2 * i] = std::cos(2 * M_PI * i / (big.size() / 2));
        big[2 * i + 1] = std::sin(2 * M_PI * i / (big.size() / 2));
    }
    EXPECT_EQ(cov_workspace_create(big.data(), big.size() / 2, &w), COV_EINVAL)
        << "too many vertices";
    Workspace ok = ws_from({0, 0, 10, 0, 10, 10, 0, 10});
    const double area = cov_workspace_area_m2(ok.get());
    EXPECT_EQ(cov_workspace_add_hole(ok.get(), line.data(), 3), COV_EINVAL);
    EXPECT_EQ(cov_workspace_add_hole(ok.get(), nan.data(), 3), COV_EINVAL);
    EXPECT_EQ(cov_workspace_add_hole(nullptr, line.data(), 3), COV_EINVAL);
    EXPECT_EQ(cov_workspace_area_m2(ok.get()), area);
    const std::vector<double> tiny = {1, 1, 1.1, 1, 1.1, 1.1};
    for (int i = 0; i < COV_WORKSPACE_MAX_HOLES; i++)
        ASSERT_EQ(cov_workspace_add_hole(ok.get(), tiny.data(), 3), COV_OK);
    EXPECT_EQ(cov_workspace_add_hole(ok.get(), tiny.data(), 3), COV_EINVAL) << "too many holes";
    EXPECT_FALSE(cov_workspace_contains(ok.get(), NAN, 1.0));
    // region with a bad geometry
    cov_region_t *r = nullptr;
    cov_grid_config_t cfg = grid_config(0, 0, 0.0, 10, 10, default_levels(4));
    EXPECT_EQ(cov_region_create(&cfg, ok.get(), &r), COV_EINVAL);
    cfg.cell_m = 1.0;
    EXPECT_EQ(cov_region_create(&cfg, nullptr, &r), COV_EINVAL);
    cov_workspace_destroy(nullptr);
    cov_region_destroy(nullptr);
}

// GIVEN a workspace far outside the grid (1e10 m east) WHEN rasterised THEN
// an empty region, promptly.
TEST(Region, FarAwayWorkspaceIsEmpty) {
    const cov_grid_config_t cfg = grid_config(0.0, 0.0, 0.5, 100, 100, default_levels(4));
    Workspace w = ws_from({1e10, 1.0, 1e10 + 20.0, 1.0, 1e10 + 20.0, 30.0});
    Region r = region_of(cfg, w.get());
    EXPECT_EQ(cov_region_cells(r.get()), 0u);
}

} // namespace

namespace {

// GIVEN a 100 m x 50 m workspace with one hole WHEN candidate holes are checked
// THEN one inside is accepted; one poking out of the outer ring, one overlapping
// the hole, one around it and one outside are refused, naming the vertex.
TEST(Workspace, CheckHoleRefusesHolesThatAreNotKeepOut) {
    Workspace w = ws_from({0, 0, 100, 0, 100, 50, 0, 50});
    const std::vector<double> h1 = {40, 20, 60, 20, 60, 30, 40, 30};
    ASSERT_EQ(cov_workspace_add_hole(w.get(), h1.data(), 4), COV_OK);
    size_t bad = 99;
    const std::vector<double> ok = {10, 10, 20, 10, 20, 20};
    EXPECT_EQ(cov_workspace_check_hole(w.get(), ok.data(), 3, &bad), COV_OK);
    EXPECT_EQ(bad, 3u) << "no offending vertex: n";
    const std::vector<double> out = {90, 10, 110, 10, 95, 20}; // vertex 1 beyond x = 100
    EXPECT_EQ(cov_workspace_check_hole(w.get(), out.data(), 3, &bad), COV_ERANGE);
    EXPECT_EQ(bad, 1u);
    const std::vector<double> overlap = {30, 22, 45, 22, 30, 28}; // vertex 1 in the hole
    EXPECT_EQ(cov_workspace_check_hole(w.get(), overlap.data(), 3, &bad), COV_ERANGE);
    EXPECT_EQ(bad, 1u);
    // every vertex outside the hole, but edges 0 and 2 cross it
    const std::vector<double> across = {50, 10, 55, 40, 45, 40};
    EXPECT_EQ(cov_workspace_check_hole(w.get(), across.data(), 3, &bad), COV_ERANGE);
    EXPECT_EQ(bad, 0u);
    const std::vector<double> around = {30, 15, 70, 15, 70, 35, 30, 35};
    EXPECT_EQ(cov_workspace_check_hole(w.get(), around.data(), 4, &bad), COV_ERANGE);
    EXPECT_EQ(bad, 0u);
    const std::vector<double> away = {200, 0, 210, 0, 210, 10};
    EXPECT_EQ(cov_workspace_check_hole(w.get(), away.data(), 3, &bad), COV_ERANGE);
    EXPECT_EQ(bad, 0u);
    const std::vector<double> flat = {10, 10, 20, 10, 30, 10};
    EXPECT_EQ(cov_workspace_check_hole(w.get(), flat.data(), 3, &bad), COV_EINVAL);
    // AND the workspace is unchanged: still one hole
    EXPECT_EQ(cov_workspace_ring_count(w.get()), 2u);
}

} // namespace
