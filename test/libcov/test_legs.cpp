// test_legs.cpp — libcov/src/legs.c through libcov/legs.h: survey lines clipped
// to non-convex workspaces with holes, and the workspace's long axis.
#include "support.hpp"

using namespace covtest;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Workspace make_ws(const std::vector<double> &outer, const std::vector<std::vector<double>> &holes) {
    cov_workspace_t *w = nullptr;
    EXPECT_EQ(cov_workspace_create(outer.data(), outer.size() / 2, &w), COV_OK);
    for (const auto &h : holes)
        EXPECT_EQ(cov_workspace_add_hole(w, h.data(), h.size() / 2), COV_OK);
    return Workspace(w);
}

std::vector<cov_leg_segment_t> clip(const cov_workspace_t *w, const cov_survey_frame_t &f,
                                    double d) {
    std::vector<cov_leg_segment_t> out(64);
    size_t n = 0;
    EXPECT_EQ(cov_leg_clip(w, &f, d, out.data(), out.size(), &n), COV_OK);
    out.resize(n);
    return out;
}

double point_inside(const cov_workspace_t *w, const cov_survey_frame_t &f, double s, double d) {
    double x, y;
    cov_survey_to_local(&f, s, d, &x, &y);
    return cov_workspace_contains(w, x, y);
}

// Segments ordered, none shorter than COV_LEG_MIN_M, none touching the next,
// every midpoint inside and every gap's midpoint (and the line beyond the
// ends) outside.
testing::AssertionResult pieces_consistent(const cov_workspace_t *w, const cov_survey_frame_t &f,
                                           double d, const std::vector<cov_leg_segment_t> &segs) {
    for (size_t i = 0; i < segs.size(); i++) {
        const cov_leg_segment_t &g = segs[i];
        if (!(g.s1_m - g.s0_m >= COV_LEG_MIN_M))
            return testing::AssertionFailure()
                   << "segment " << i << " has length " << g.s1_m - g.s0_m;
        if (!point_inside(w, f, 0.5 * (g.s0_m + g.s1_m), d))
            return testing::AssertionFailure() << "segment " << i << " [" << g.s0_m << ", "
                                               << g.s1_m << "] at d=" << d << ": midpoint outside";
        if (i > 0 && !(g.s0_m - segs[i - 1].s1_m >= COV_LEG_MIN_M))
            return testing::AssertionFailure() << "segments " << i - 1 << " and " << i << " touch";
        if (i > 0 && point_inside(w, f, 0.5 * (segs[i - 1].s1_m + g.s0_m), d))
            return testing::AssertionFailure() << "gap before segment " << i << ": midpoint inside";
    }
    if (!segs.empty() && (point_inside(w, f, segs.front().s0_m - 0.01, d) ||
                          point_inside(w, f, segs.back().s1_m + 0.01, d)))
        return testing::AssertionFailure() << "inside beyond the first or last segment";
    return testing::AssertionSuccess();
}

double total_length(const std::vector<cov_leg_segment_t> &segs) {
    double l = 0.0;
    for (const auto &g : segs)
        l += g.s1_m - g.s0_m;
    return l;
}

const std::vector<double> kRect = {0, 0, 100, 0, 100, 50, 0, 50};
// An L: a 100 m x 20 m foot along the south, a 20 m x 60 m stem on the west.
const std::vector<double> kL = {0, 0, 100, 0, 100, 20, 20, 20, 20, 80, 0, 80};
// A U: two 20 m wide arms rising 60 m from a 20 m base, 100 m wide.
const std::vector<double> kU = {0, 0, 100, 0, 100, 80, 80, 80, 80, 20, 20, 20, 20, 80, 0, 80};

// GIVEN a 100 m x 50 m rectangle WHEN lines run north at x = 30 and at 37 deg
// through its centre THEN each is one segment, edge to edge.
TEST(Legs, ConvexGivesOneSegmentEdgeToEdge) {
    Workspace w = make_ws(kRect, {});
    const cov_survey_frame_t north{0, 0, 0};
    auto s = clip(w.get(), north, 30.0);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(s[0].s0_m, 0.0, 1e-12);
    EXPECT_NEAR(s[0].s1_m, 50.0, 1e-12);
    EXPECT_NEAR(s[0].x0_m, 30.0, 1e-12);
    EXPECT_NEAR(s[0].y1_m, 50.0, 1e-12);
    const cov_survey_frame_t tilted{50, 25, 37 * kDeg};
    s = clip(w.get(), tilted, 0.0);
    ASSERT_EQ(s.size(), 1u);
    // through the centre at 37 deg from north the line leaves by the long edges
    EXPECT_NEAR(s[0].s1_m - s[0].s0_m, 50.0 / std::cos(37 * kDeg), 1e-9);
    EXPECT_TRUE(pieces_consistent(w.get(), tilted, 0.0, s));
    // AND a line beyond the rectangle misses it
    EXPECT_TRUE(clip(w.get(), north, 130.0).empty());
}

// GIVEN the L WHEN north lines cross the stem and the foot only
// THEN 80 m and 20 m pieces; an east line across the stem and foot, 100 m.
TEST(Legs, LShapeFollowsTheConcaveOutline) {
    Workspace w = make_ws(kL, {});
    const cov_survey_frame_t north{0, 0, 0}, east{0, 0, 90 * kDeg};
    auto s = clip(w.get(), north, 10.0);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 80.0, 1e-9);
    s = clip(w.get(), north, 60.0);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 20.0, 1e-9);
    // east: c = -y, so d = -10 is the line y = 10 through the foot
    s = clip(w.get(), east, -10.0);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 100.0, 1e-9);
    s = clip(w.get(), east, -50.0);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 20.0, 1e-9);
    EXPECT_TRUE(pieces_consistent(w.get(), east, -50.0, s));
}

// GIVEN the U WHEN an east line crosses both arms THEN two segments, one per
// arm, in the order flown; flown west, the same two in the other order.
TEST(Legs, UShapeGivesTwoSegmentsInFlightOrder) {
    Workspace w = make_ws(kU, {});
    const cov_survey_frame_t east{0, 0, 90 * kDeg}, west{0, 0, 270 * kDeg};
    auto s = clip(w.get(), east, -50.0);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_NEAR(s[0].x0_m, 0.0, 1e-9);
    EXPECT_NEAR(s[0].x1_m, 20.0, 1e-9);
    EXPECT_NEAR(s[1].x0_m, 80.0, 1e-9);
    EXPECT_NEAR(s[1].x1_m, 100.0, 1e-9);
    EXPECT_TRUE(pieces_consistent(w.get(), east, -50.0, s));
    s = clip(w.get(), west, 50.0); // west: c = +y
    ASSERT_EQ(s.size(), 2u);
    EXPECT_NEAR(s[0].x0_m, 100.0, 1e-9);
    EXPECT_NEAR(s[1].x1_m, 0.0, 1e-9);
}

// GIVEN the rectangle with a 20 m x 10 m keep-out hole in its middle
// WHEN lines cross the hole, and pass beside it
// THEN two segments that stop at the hole's edges, or one.
TEST(Legs, HoleInTheMiddleSplitsTheLine) {
    Workspace w = make_ws(kRect, {{40, 20, 60, 20, 60, 30, 40, 30}});
    const cov_survey_frame_t north{0, 0, 0};
    auto s = clip(w.get(), north, 50.0);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_NEAR(s[0].s1_m, 20.0, 1e-9);
    EXPECT_NEAR(s[1].s0_m, 30.0, 1e-9);
    EXPECT_NEAR(total_length(s), 40.0, 1e-9);
    EXPECT_TRUE(pieces_consistent(w.get(), north, 50.0, s));
    EXPECT_EQ(clip(w.get(), north, 70.0).size(), 1u);
    // AND a 37 deg line through the hole's centre is split too
    const cov_survey_frame_t tilted{50, 25, 37 * kDeg};
    s = clip(w.get(), tilted, 0.0);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_TRUE(pieces_consistent(w.get(), tilted, 0.0, s));
}

// GIVEN lines exactly through vertices: the tip of a diamond, the reflex corner
// of the L, the corner of a hole; and exactly along edges
// WHEN clipped THEN no zero-length piece, no piece counted twice, no split at
// a vertex the line only grazes.
TEST(Legs, ThroughAVertexAndAlongAnEdgeCountOnce) {
    const cov_survey_frame_t north{0, 0, 0}, east{0, 0, 90 * kDeg};
    Workspace diamond = make_ws({50, 0, 100, 50, 50, 100, 0, 50}, {});
    EXPECT_TRUE(clip(diamond.get(), north, 0.0).empty()) << "west tip, workspace to starboard";
    EXPECT_TRUE(clip(diamond.get(), north, 100.0).empty()) << "east tip";
    auto s = clip(diamond.get(), north, 50.0); // through the north and south tips
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 100.0, 1e-9);
    Workspace l = make_ws(kL, {});
    s = clip(l.get(), north, 20.0); // along the stem's east edge through the reflex corner
    ASSERT_EQ(s.size(), 1u) << "the foot only (the stem is to port)";
    EXPECT_NEAR(total_length(s), 20.0, 1e-9);
    s = clip(l.get(), east, -20.0); // east along the foot's top edge: the foot to starboard
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 100.0, 1e-9);
    const cov_survey_frame_t west{0, 0, 270 * kDeg};
    s = clip(l.get(), west, 20.0); // west along it: the foot to port, the stem's width only
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 20.0, 1e-9);
    s = clip(l.get(), north, 0.0); // along the west edge, the L to starboard
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 80.0, 1e-9);
    // the hole's west edge, the hole to starboard: the line is outside the hole
    Workspace holed = make_ws(kRect, {{40, 20, 60, 20, 60, 30, 40, 30}});
    s = clip(holed.get(), north, 40.0);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_NEAR(total_length(s), 40.0, 1e-9);
    // its east edge, the hole to port: one piece, not two that touch
    s = clip(holed.get(), north, 60.0);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(total_length(s), 50.0, 1e-9);
}

// A star-shaped (non-convex) ring of n vertices, radii in [r0, r1].
std::vector<double> star(std::mt19937_64 &rng, double cx, double cy, double r0, double r1, int n) {
    std::uniform_real_distribution<double> u(r0, r1);
    std::vector<double> xy;
    for (int i = 0; i < n; i++) {
        const double a = 2.0 * 3.14159265358979323846 * i / n, r = u(rng);
        xy.push_back(cx + r * std::sin(a));
        xy.push_back(cy + r * std::cos(a));
    }
    return xy;
}

// GIVEN 60 seeded non-convex stars with two star holes each
// WHEN 40 lines of random heading and offset are clipped to each
// THEN every piece's midpoint is inside, every gap's outside, and points
// sampled every 0.5 m along the line are inside exactly within the pieces.
TEST(Legs, RandomNonConvexWithHolesMatchesTheInsideTest) {
    std::mt19937_64 rng(15);
    std::uniform_real_distribution<double> head(0.0, 2.0 * 3.14159265358979323846), off(-90, 90);
    size_t multi = 0;
    for (int poly = 0; poly < 60; poly++) {
        Workspace w = make_ws(star(rng, 0, 0, 40, 100, 17),
                              {star(rng, -15, 0, 4, 10, 7), star(rng, 15, 5, 4, 10, 9)});
        for (int line = 0; line < 40; line++) {
            const cov_survey_frame_t f{3.0, -2.0, head(rng)};
            const double d = off(rng);
            const auto segs = clip(w.get(), f, d);
            multi += segs.size() > 1;
            ASSERT_TRUE(pieces_consistent(w.get(), f, d, segs)) << "polygon " << poly;
            for (double s = -120.0; s <= 120.0; s += 0.5) {
                bool in_seg = false, near_end = false;
                for (const auto &g : segs) {
                    in_seg |= s > g.s0_m && s < g.s1_m;
                    near_end |= std::fabs(s - g.s0_m) < 1e-6 || std::fabs(s - g.s1_m) < 1e-6;
                }
                if (!near_end) {
                    ASSERT_EQ(in_seg, point_inside(w.get(), f, s, d) != 0)
                        << "polygon " << poly << " line " << line << " s=" << s;
                }
            }
        }
    }
    EXPECT_GT(multi, 200u) << "the cases should include many split lines";
}

// GIVEN the U WHEN the out array holds one segment THEN COV_ERANGE with the true
// count and the first segment; bad arguments are COV_EINVAL.
TEST(Legs, CapacityAndArguments) {
    Workspace w = make_ws(kU, {});
    const cov_survey_frame_t east{0, 0, 90 * kDeg};
    cov_leg_segment_t one;
    size_t n = 0;
    EXPECT_EQ(cov_leg_clip(w.get(), &east, -50.0, &one, 1, &n), COV_ERANGE);
    EXPECT_EQ(n, 2u);
    EXPECT_NEAR(one.x1_m, 20.0, 1e-9);
    EXPECT_EQ(cov_leg_clip(w.get(), &east, -50.0, nullptr, 0, &n), COV_ERANGE);
    EXPECT_EQ(cov_leg_clip(w.get(), &east, NAN, &one, 1, &n), COV_EINVAL);
    const cov_survey_frame_t bad{0, INFINITY, 0};
    EXPECT_EQ(cov_leg_clip(w.get(), &bad, 0.0, &one, 1, &n), COV_EINVAL);
    EXPECT_EQ(cov_leg_clip(nullptr, &east, 0.0, &one, 1, &n), COV_EINVAL);
    EXPECT_EQ(cov_leg_clip(w.get(), &east, 0.0, &one, 1, nullptr), COV_EINVAL);
}

// GIVEN a frame at 37 deg WHEN a point goes local -> survey -> local THEN it comes
// back; and the survey extent of the rectangle bounds every vertex.
TEST(Legs, SurveyFrameRoundTripAndExtent) {
    const cov_survey_frame_t f{12.0, -7.0, 37 * kDeg};
    double s, c, x, y;
    cov_survey_from_local(&f, 40.0, 30.0, &s, &c);
    cov_survey_to_local(&f, s, c, &x, &y);
    EXPECT_NEAR(x, 40.0, 1e-12);
    EXPECT_NEAR(y, 30.0, 1e-12);
    // a point straight ahead is at c = 0, one to starboard at s = 0
    cov_survey_from_local(&f, 12.0 + std::sin(37 * kDeg), -7.0 + std::cos(37 * kDeg), &s, &c);
    EXPECT_NEAR(s, 1.0, 1e-12);
    EXPECT_NEAR(c, 0.0, 1e-12);
    Workspace w = make_ws(kRect, {});
    const cov_survey_frame_t east{0, 0, 90 * kDeg};
    double s0, s1, c0, c1;
    ASSERT_EQ(cov_workspace_survey_extent(w.get(), &east, &s0, &s1, &c0, &c1), COV_OK);
    EXPECT_NEAR(s0, 0.0, 1e-9);
    EXPECT_NEAR(s1, 100.0, 1e-9);
    EXPECT_NEAR(c0, -50.0, 1e-9);
    EXPECT_NEAR(c1, 0.0, 1e-9);
}

// Width of the ring across heading h (its extent along the starboard normal).
double width_across(const std::vector<double> &xy, double h) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < xy.size(); i += 2) {
        const double c = xy[i] * std::cos(h) - xy[i + 1] * std::sin(h);
        lo = std::min(lo, c);
        hi = std::max(hi, c);
    }
    return hi - lo;
}

double long_axis_deg(const std::vector<double> &xy, double *width) {
    Workspace w = make_ws(xy, {});
    double h = -1.0;
    EXPECT_EQ(cov_workspace_long_axis(w.get(), &h, width), COV_OK);
    EXPECT_GE(h, 0.0);
    EXPECT_LT(h, 3.14159265358979323846);
    return h / kDeg;
}

// GIVEN rectangles 300 m E x 200 m N and 200 m E x 300 m N, a 300 m x 100 m one
// rotated to 37 deg, and a square WHEN the long axis is taken THEN east, north,
// 37 deg and (a tie) north, each with the short side as its width.
TEST(Legs, LongAxisOfRectangles) {
    double w = 0.0;
    EXPECT_NEAR(long_axis_deg({0, 0, 300, 0, 300, 200, 0, 200}, &w), 90.0, 1e-9);
    EXPECT_NEAR(w, 200.0, 1e-9);
    EXPECT_NEAR(long_axis_deg({0, 0, 200, 0, 200, 300, 0, 300}, &w), 0.0, 1e-9);
    EXPECT_NEAR(w, 200.0, 1e-9);
    const double a = 37 * kDeg;
    const double fx = std::sin(a), fy = std::cos(a), nx = std::cos(a), ny = -std::sin(a);
    const std::vector<double> rot = {10,
                                     20,
                                     10 + 300 * fx,
                                     20 + 300 * fy,
                                     10 + 300 * fx + 100 * nx,
                                     20 + 300 * fy + 100 * ny,
                                     10 + 100 * nx,
                                     20 + 100 * ny};
    EXPECT_NEAR(long_axis_deg(rot, &w), 37.0, 1e-9);
    EXPECT_NEAR(w, 100.0, 1e-9);
    EXPECT_NEAR(long_axis_deg({0, 0, 50, 0, 50, 50, 0, 50}, &w), 0.0, 1e-9);
    EXPECT_NEAR(w, 50.0, 1e-9);
}

// GIVEN the L (and a longer, thinner one) WHEN the long axis is taken THEN its
// width is the minimum over headings sampled every 0.01 deg (within what the
// sampling can resolve) and the width across the returned heading.
TEST(Legs, LongAxisOfAnLMatchesASampledMinimum) {
    for (const auto &xy :
         {kL, std::vector<double>{0, 0, 300, 0, 300, 30, 30, 30, 30, 120, 0, 120}}) {
        double w = 0.0;
        const double h = long_axis_deg(xy, &w) * kDeg;
        double best = INFINITY;
        for (double t = 0.0; t < 180.0; t += 0.01)
            best = std::min(best, width_across(xy, t * kDeg));
        EXPECT_NEAR(w, width_across(xy, h), 1e-9);
        EXPECT_LE(w, best + 1e-9);
        EXPECT_GT(w, best - 0.05);
    }
}

} // namespace
