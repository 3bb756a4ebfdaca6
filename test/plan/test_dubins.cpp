// test_dubins.cpp - dubins_shortest() (daemons/covplan/dubins.hpp) against a
// brute-force sampler and against the cases known in closed form.
//
// The sampler knows nothing of the closed forms: for each word it samples the
// first arc's angle t finely on [0, 2 pi], and for each t there is exactly one
// way to finish with a straight and an arc (CSC: the straight must be tangent
// to the goal's circle) or with two arcs (CCC: the middle circle must touch
// the goal's circle). Where the residual changes sign it bisects to the exact
// t, builds the whole path, flies it (its own arc geometry) and checks that it
// reaches the goal pose. Every such path is a feasible path of that family, so
// the Dubins length must be <= each of them and equal to the best one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "dubins.hpp"

namespace {

constexpr double kPi = M_PI;
constexpr double kTwoPi = 2 * M_PI;

double mod2pi(double a) {
    double m = std::fmod(a, kTwoPi);
    return m < 0 ? m + kTwoPi : m;
}

// Math-frame pose (angle counter-clockwise from east), the sampler's frame.
struct MPose {
    double x, y, th;
};
MPose to_math(const cov::Pose2 &p) {
    return {p.x_m, p.y_m, kPi / 2 - p.heading_rad};
}
double nx(double th) {
    return -std::sin(th);
} // left normal
double ny(double th) {
    return std::cos(th);
}

// One sampled path: segment turns (+1 left, -1 right, 0 straight) and lengths.
struct Sampled {
    int turn[3];
    double len_m[3];
    double total() const { return len_m[0] + len_m[1] + len_m[2]; }
};

MPose fly(MPose p, const Sampled &s, double r) {
    for (int i = 0; i < 3; i++) {
        if (s.turn[i] == 0) {
            p.x += s.len_m[i] * std::cos(p.th);
            p.y += s.len_m[i] * std::sin(p.th);
            continue;
        }
        const double k = s.turn[i];
        const double cx = p.x + k * r * nx(p.th), cy = p.y + k * r * ny(p.th);
        p.th += k * s.len_m[i] / r;
        p.x = cx - k * r * nx(p.th);
        p.y = cy - k * r * ny(p.th);
    }
    return p;
}

// The residual of the family at first-arc angle t, and the path it implies.
struct Family {
    int s1, s2; // first and last turn; CCC when ccc (middle = -s1, s2 = s1)
    bool ccc;
    MPose a, b; // start, goal
    double r;

    double residual(double t, Sampled *out) const {
        const double th = a.th + s1 * t;
        const double c1x = a.x + s1 * r * nx(a.th), c1y = a.y + s1 * r * ny(a.th);
        const double px = c1x - s1 * r * nx(th), py = c1y - s1 * r * ny(th);
        const double gx = b.x + s2 * r * nx(b.th), gy = b.y + s2 * r * ny(b.th);
        if (!ccc) {
            const double f = (gx - px) * nx(th) + (gy - py) * ny(th) - s2 * r;
            const double L = (gx - px) * std::cos(th) + (gy - py) * std::sin(th);
            *out = {{s1, 0, s2}, {r * t, L, r * mod2pi(s2 * (b.th - th))}};
            return f;
        }
        const int sm = -s1;
        const double mx = px + sm * r * nx(th), my = py + sm * r * ny(th);
        const double tx = (mx + gx) / 2, ty = (my + gy) / 2;
        const double tth = std::atan2(-(mx - tx) / (sm * r), (my - ty) / (sm * r));
        *out = {{s1, sm, s1}, {r * t, r * mod2pi(sm * (tth - th)), r * mod2pi(s1 * (b.th - tth))}};
        return std::hypot(mx - gx, my - gy) - 2 * r;
    }
};

// Every path of the six families found by sampling t and bisecting.
std::vector<Sampled> sample_all(const cov::Pose2 &from, const cov::Pose2 &to, double r) {
    std::vector<Sampled> out;
    const int n = 4000;
    for (int w = 0; w < 6; w++) {
        const bool ccc = w >= 4;
        const int s1 = (w == 0 || w == 2 || w == 5) ? 1 : -1;
        const int s2 = ccc ? s1 : ((w == 0 || w == 3) ? 1 : -1);
        const Family fam{s1, s2, ccc, to_math(from), to_math(to), r};
        Sampled p;
        double t0 = 0, f0 = fam.residual(0, &p);
        for (int i = 1; i <= n; i++) {
            const double t1 = kTwoPi * i / n;
            const double f1 = fam.residual(t1, &p);
            if ((f0 < 0) != (f1 < 0)) {
                double lo = t0, hi = t1, flo = f0;
                for (int k = 0; k < 80; k++) {
                    const double mid = (lo + hi) / 2, fm = fam.residual(mid, &p);
                    ((fm < 0) == (flo < 0) ? lo : hi) = mid;
                }
                fam.residual(lo, &p);
                if (p.len_m[1] >= 0)
                    out.push_back(p);
            }
            t0 = t1;
            f0 = f1;
        }
    }
    return out;
}

double angle_diff(double a, double b) {
    return std::fabs(std::remainder(a - b, kTwoPi));
}

testing::AssertionResult reaches(const MPose &got, const cov::Pose2 &goal, double tol_m) {
    const MPose g = to_math(goal);
    const double dp = std::hypot(got.x - g.x, got.y - g.y), dh = angle_diff(got.th, g.th);
    if (dp <= tol_m && dh <= tol_m)
        return testing::AssertionSuccess();
    return testing::AssertionFailure()
           << "ends " << dp << " m and " << dh << " rad from the goal (" << goal.x_m << ", "
           << goal.y_m << ", " << goal.heading_rad << ")";
}

MPose end_of(const cov::Pose2 &from, const cov::DubinsPath &p) {
    return to_math(cov::dubins_pose_at(from, p, p.length_m));
}

} // namespace

// GIVEN 150 random pose pairs (up to 80 m apart, any headings), r = 14.3 m
// WHEN  the Dubins path and every sampled CSC / CCC path are computed
// THEN  each sampled path reaches the goal, the Dubins path reaches it, is no
//       longer than any sampled path (+1e-6 m) and equals the best (1e-6 m)
TEST(Dubins, NoSampledPathIsShorterAndTheBestMatches) {
    std::mt19937_64 rng(15);
    std::uniform_real_distribution<double> pos(-40, 40), hdg(-kPi, kPi);
    const double r = 14.3;
    for (int c = 0; c < 150; c++) {
        const cov::Pose2 a{pos(rng), pos(rng), hdg(rng)}, b{pos(rng), pos(rng), hdg(rng)};
        const cov::DubinsPath d = cov::dubins_shortest(a, b, r);
        ASSERT_GE(d.word, 0);
        EXPECT_TRUE(reaches(end_of(a, d), b, 1e-6)) << "case " << c << " word " << d.word;
        const std::vector<Sampled> all = sample_all(a, b, r);
        ASSERT_FALSE(all.empty()) << "case " << c;
        double best = INFINITY;
        for (const Sampled &s : all) {
            ASSERT_TRUE(reaches(fly(to_math(a), s, r), b, 1e-6)) << "case " << c;
            EXPECT_LE(d.length_m, s.total() + 1e-6) << "case " << c;
            best = std::min(best, s.total());
        }
        EXPECT_NEAR(d.length_m, best, 1e-6) << "case " << c << " word " << d.word;
    }
}

// GIVEN poses far apart (1-5 km)
// WHEN  the Dubins path is computed
// THEN  it is longer than the straight distance by less than 2 pi r + 2 r,
//       and no shorter than it
TEST(Dubins, FarGoalCostsTheDistancePlusAtMostTwoTurns) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> pos(-5000, 5000), hdg(0, kTwoPi);
    const double r = 14.3;
    for (int c = 0; c < 100; c++) {
        const cov::Pose2 a{pos(rng), pos(rng), hdg(rng)}, b{pos(rng), pos(rng), hdg(rng)};
        const double dist = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
        if (dist < 1000)
            continue;
        const cov::DubinsPath d = cov::dubins_shortest(a, b, r);
        EXPECT_GE(d.length_m, dist - 1e-9);
        EXPECT_LT(d.length_m, dist + 2 * kPi * r + 2 * r);
    }
}

// GIVEN the goal 100 m straight ahead on the same heading (north, then 37 deg)
// THEN  the path is that straight: 100 m, no arcs
TEST(Dubins, StraightAhead) {
    for (double h : {0.0, 37 * kPi / 180}) {
        const cov::Pose2 a{10, -5, h}, b{10 + 100 * std::sin(h), -5 + 100 * std::cos(h), h};
        const cov::DubinsPath d = cov::dubins_shortest(a, b, 14.3);
        EXPECT_NEAR(d.length_m, 100, 1e-9);
        EXPECT_NEAR(d.segment_m[1], 100, 1e-9);
    }
}

// GIVEN a U-turn between parallel legs 2r apart (north at x = 0, south at x = 2r)
// THEN  it is one half circle to starboard: pi r, word RSR with no straight
TEST(Dubins, UTurnAtTwoRadiiIsAHalfCircle) {
    const double r = 14.3;
    const cov::DubinsPath d = cov::dubins_shortest({0, 0, 0}, {2 * r, 0, kPi}, r);
    EXPECT_NEAR(d.length_m, kPi * r, 1e-9);
    EXPECT_EQ(d.word, cov::kRSR);
    EXPECT_NEAR(d.segment_m[1], 0, 1e-9);
    // and to port, westward
    EXPECT_NEAR(cov::dubins_shortest({0, 0, 0}, {-2 * r, 0, kPi}, r).length_m, kPi * r, 1e-9);
}

// GIVEN a U-turn between legs closer than 2r (the 22 m at r = 14 m)
// THEN  the vehicle must loop: LRL, a small turn away, most of a circle and a
//       small turn back, r (pi + 4 phi) with cos phi = (s + 2r) / 4r: 70.1 m,
//       against pi r = 44 m for a 2r U-turn (the "about 90 m" of issue 15 is
//       covsim's own loop, which its guidance does not fly optimally);
//       skipping a line (44 m) needs no loop: two quarter circles and a
//       straight, pi r + 44 - 2r = 60.0 m
TEST(Dubins, UTurnCloserThanTwoRadiiLoops) {
    const double r = 14.0, s = 22.0;
    const cov::DubinsPath loop = cov::dubins_shortest({0, 0, 0}, {s, 0, kPi}, r);
    EXPECT_EQ(loop.word, cov::kLRL);
    EXPECT_NEAR(loop.length_m, r * (kPi + 4 * std::acos((s + 2 * r) / (4 * r))), 1e-9);
    std::vector<Sampled> all = sample_all({0, 0, 0}, {s, 0, kPi}, r);
    double best = INFINITY;
    for (const Sampled &p : all)
        best = std::min(best, p.total());
    EXPECT_NEAR(loop.length_m, best, 1e-6);
    const cov::DubinsPath skip = cov::dubins_shortest({0, 0, 0}, {2 * s, 0, kPi}, r);
    EXPECT_EQ(skip.word, cov::kRSR);
    EXPECT_NEAR(skip.length_m, kPi * r + 2 * s - 2 * r, 1e-9);
}

// GIVEN the same pose twice, and a bad radius / non-finite pose
// THEN  the first costs 0; the others return word -1
TEST(Dubins, DegenerateInputs) {
    const cov::Pose2 p{3, 4, 1};
    EXPECT_EQ(cov::dubins_shortest(p, p, 10).length_m, 0);
    EXPECT_EQ(cov::dubins_shortest(p, {5, 6, 0}, 0).word, -1);
    EXPECT_EQ(cov::dubins_shortest(p, {NAN, 6, 0}, 10).word, -1);
    EXPECT_TRUE(cov::dubins_points(p, cov::dubins_shortest(p, p, 0), 1).empty());
}

// GIVEN a path
// WHEN  it is sampled every metre
// THEN  consecutive points are <= 1 m apart and the last is the goal
TEST(Dubins, PointsFollowThePath) {
    const cov::Pose2 a{0, 0, 0.3}, b{-30, 12, 2.5};
    const cov::DubinsPath d = cov::dubins_shortest(a, b, 14.3);
    const std::vector<cov::Pose2> pts = cov::dubins_points(a, d, 1.0);
    ASSERT_GE(pts.size(), 2u);
    for (size_t i = 1; i < pts.size(); i++)
        EXPECT_LE(std::hypot(pts[i].x_m - pts[i - 1].x_m, pts[i].y_m - pts[i - 1].y_m), 1.0 + 1e-9);
    EXPECT_TRUE(reaches(to_math(pts.back()), b, 1e-6));
}
