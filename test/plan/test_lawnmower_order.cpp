// test_lawnmower_order.cpp - the lawnmower baseline's order
// ([plan] lawnmower_order, planner_lawnmower.hpp): the candidate orders, their
// Dubins path, and the legs PlanCore hands out in each order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cov/common/core_status.hpp"
#include "cov/common/toml_table.hpp"
#include "plan_config.hpp"
#include "plan_core.hpp"
#include "plan_scenario.hpp"
#include "planner_lawnmower.hpp"

namespace {

// The default scenario's box (300 m x 200 m), legs 20 m beyond it.
const cov::LegGeometry kLegs(0, 0, 300, 200, 20);
constexpr double kSpacing = 22.1, kRadius = 14.3;

testing::AssertionResult is_permutation(const std::vector<int> &o, int n) {
    std::vector<int> s = o;
    std::sort(s.begin(), s.end());
    for (int i = 0; i < n; i++)
        if (static_cast<int>(s.size()) != n || s[static_cast<size_t>(i)] != i)
            return testing::AssertionFailure() << "not a permutation of 0.." << n - 1;
    return testing::AssertionSuccess();
}

// Turns between legs fewer than `apart` legs apart.
int turns_closer_than(const std::vector<int> &o, int apart) {
    int k = 0;
    for (size_t i = 1; i < o.size(); i++)
        k += std::abs(o[i] - o[i - 1]) < apart;
    return k;
}

// Turns between legs less than 2r apart at this spacing: the loops.
int loops(const std::vector<int> &o, double spacing_m) {
    return turns_closer_than(o, static_cast<int>(std::ceil(2 * kRadius / spacing_m)));
}

// Every leg PlanCore hands out until done, the vehicle moved to each leg's end.
std::vector<cov::PlanDecision> fly_all(cov::LawnmowerOrder order, cov::PlannerKind kind) {
    cov::PlanConfig p = plan_test::scenario_config(kind); // 120 m x 80 m
    p.lawnmower_order = order;
    cov_curve_t *curve = nullptr;
    cov_grid_t *g = nullptr;
    cov_lookmodel_t *lm = nullptr;
    EXPECT_EQ(cov_curve_preset(p.curve.c_str(), &curve), COV_OK);
    const cov::CurvePtr c(curve);
    EXPECT_TRUE(plan_test::scenario_map(p, curve, &g, &lm));
    const cov::GridPtr grid(g);
    const cov::LookModelPtr look(lm);
    cov::PlanCore core(p);
    std::vector<cov::PlanDecision> out;
    double vx = 0, vy = 0; // launched at the workspace's corner
    for (int i = 0; i < 100 && g; i++) {
        const cov::PlanDecision d = core.decide(g, vx, vy);
        if (d.done)
            break;
        out.push_back(d);
        vx = d.end_x_m;
        vy = d.end_y_m;
    }
    return out;
}

} // namespace

// GIVEN the default box at the ideal spacing
// WHEN  the offsets are laid out
// THEN  they run west to east from the west edge, every 22.1 m, the last on
//       the east edge: 15 legs
TEST(LawnmowerOrder, OffsetsRunEdgeToEdge) {
    const std::vector<double> o = cov::lawnmower_offsets(0, 300, kSpacing);
    ASSERT_EQ(o.size(), 15u);
    EXPECT_EQ(o.front(), 0.0);
    EXPECT_EQ(o.back(), 300.0);
    for (size_t i = 1; i + 1 < o.size(); i++)
        EXPECT_NEAR(o[i] - o[i - 1], kSpacing, 1e-9);
}

// GIVEN n legs, n = 1..20, strides up to 4
// WHEN  the candidate orders are made
// THEN  each is a permutation; sequential turns between neighbours every
//       time; an order of stride m turns fewer than m legs apart at most
//       m - 1 times (where it comes back)
TEST(LawnmowerOrder, InterlacedOrdersAreFullAndComeBackAtMostStrideMinusOneTimes) {
    for (int n = 1; n <= 20; n++) {
        const std::vector<std::vector<int>> all = cov::lawnmower_orders(n, 4);
        size_t want = 2;
        for (int m = 2; m <= std::min(4, n); m++)
            want += 2 * static_cast<size_t>(m);
        ASSERT_EQ(all.size(), want) << "n " << n;
        for (size_t k = 0; k < all.size(); k++)
            EXPECT_TRUE(is_permutation(all[k], n)) << "n " << n << " order " << k;
        EXPECT_EQ(turns_closer_than(all[0], 2), n - 1);
        size_t k = 2;
        for (int m = 2; m <= std::min(4, n); m++)
            for (int j = 0; j < 2 * m; j++, k++)
                EXPECT_LE(turns_closer_than(all[k], m), m - 1) << "n " << n << " stride " << m;
    }
}

// GIVEN the default box, launch at (0, 0), r = 14.3 m, at the lawnmower's
//       22.1 m and the overlap's 10.1 m (both < 2r = 28.6 m)
// WHEN  the sequential and the cheapest order are costed with Dubins turns
// THEN  sequential loops at every turn; the cheapest loops at most 2 / 3
//       times, and is shorter by at least 10 times what a loop costs more
//       than a turn 2 legs apart (72.5 m vs 60.5 m at 22.1 m)
TEST(LawnmowerOrder, InterlacedBeatsSequentialBelowTwoRadii) {
    for (double s : {kSpacing, 10.1}) {
        const std::vector<double> off = cov::lawnmower_offsets(0, 300, s);
        const int n = static_cast<int>(off.size());
        const std::vector<int> seq = cov::lawnmower_orders(n, 1).front();
        const double seq_m = cov::lawnmower_path_m(kLegs, off, seq, 0, 0, kRadius);
        double best_m = 0;
        const std::vector<int> best =
            cov::cheapest_lawnmower_order(kLegs, off, 0, 0, kRadius, &best_m);
        EXPECT_EQ(loops(seq, s), n - 1);
        EXPECT_LE(loops(best, s), s > 20 ? 2 : 3) << "spacing " << s;
        EXPECT_NEAR(best_m, cov::lawnmower_path_m(kLegs, off, best, 0, 0, kRadius), 1e-9);
        const double loop = cov::dubins_shortest({0, 0, 0}, {s, 0, M_PI}, kRadius).length_m;
        const double skip = cov::dubins_shortest({0, 0, 0}, {2 * s, 0, M_PI}, kRadius).length_m;
        EXPECT_GT(loop, skip);
        EXPECT_LT(best_m, seq_m - 10 * (loop - skip))
            << "sequential " << seq_m << " best " << best_m;
        // AND no path is shorter than its legs
        EXPECT_GT(best_m, n * kLegs.length_m());
    }
}

// GIVEN legs 40 m apart (>= 2r): every sequential U-turn is a plain turn
// THEN  sequential is the cheapest order: interlacing only adds path
TEST(LawnmowerOrder, SequentialIsCheapestAtTwoRadiiOrMore) {
    const std::vector<double> off = cov::lawnmower_offsets(0, 300, 40.0);
    const std::vector<int> best = cov::cheapest_lawnmower_order(kLegs, off, 0, 0, kRadius, nullptr);
    EXPECT_EQ(best, cov::lawnmower_orders(static_cast<int>(off.size()), 1).front());
}

// GIVEN the lawnmower in the sequential (default) order
// WHEN  PlanCore hands out its legs from the launch point
// THEN  they are the offsets west to east, alternating direction, the
//       reasons as before (no order named)
TEST(LawnmowerOrder, SequentialHandsOutWestToEast) {
    const std::vector<cov::PlanDecision> d =
        fly_all(cov::LawnmowerOrder::kSequential, cov::PlannerKind::kLawnmower);
    const std::vector<double> off = cov::lawnmower_offsets(0, 120, kSpacing);
    ASSERT_EQ(d.size(), off.size());
    for (size_t i = 0; i < d.size(); i++) {
        EXPECT_NEAR(d[i].offset_m, off[i], 1e-3); // the host's spacing: 22.1 m in 0.1 m steps
        EXPECT_EQ(d[i].end_y_m > d[i].start_y_m, i % 2 == 0) << i;
        EXPECT_EQ(d[i].reason.find("interlaced"), std::string::npos) << d[i].reason;
    }
}

// GIVEN the lawnmower and the overlap baseline, interlaced
// WHEN  PlanCore hands out their legs from the launch point
// THEN  every offset is flown once, at most 3 turns are loops (< 2r apart),
//       and the reasons name the order
TEST(LawnmowerOrder, InterlacedFliesEveryLegOnceSkippingOne) {
    for (cov::PlannerKind k : {cov::PlannerKind::kLawnmower, cov::PlannerKind::kOverlap}) {
        const std::vector<cov::PlanDecision> d = fly_all(cov::LawnmowerOrder::kInterlaced, k);
        ASSERT_GE(d.size(), 7u); // 120 m at 22.1 m (10.1 m for overlap), edge to edge
        std::vector<double> xs;
        std::vector<int> idx;
        for (const cov::PlanDecision &p : d) {
            xs.push_back(p.offset_m);
            EXPECT_NE(p.reason.find("interlaced"), std::string::npos) << p.reason;
        }
        std::vector<double> sorted = xs;
        std::sort(sorted.begin(), sorted.end());
        EXPECT_TRUE(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
        for (double x : xs)
            idx.push_back(static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), x) -
                                           sorted.begin()));
        const double spacing = sorted[1] - sorted[0];
        EXPECT_LE(loops(idx, spacing), 3) << cov::planner_name(k);
        EXPECT_LT(loops(idx, spacing), static_cast<int>(d.size()) - 1) << cov::planner_name(k);
    }
}

// GIVEN [plan] lawnmower_order = "zigzag", then "interlaced"
// WHEN  the config is loaded
// THEN  the first is a ConfigError naming the key and the value; the second parses
TEST(LawnmowerOrder, TheConfigRefusesAnUnknownOrderNamingIt) {
    const cov_objective_t obj{0.9, 0.95, 0.95, 0.985};
    const std::vector<double> ws{0, 0, 10, 0, 10, 10};
    try {
        cov::load_plan_config(cov::parse_toml_string("[plan]\nlawnmower_order = \"zigzag\"\n"), ws,
                              obj);
        FAIL() << "no ConfigError";
    } catch (const cov::ConfigError &e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("lawnmower_order"), std::string::npos) << m;
        EXPECT_NE(m.find("zigzag"), std::string::npos) << m;
    }
    const cov::PlanConfig c = cov::load_plan_config(
        cov::parse_toml_string("[plan]\nlawnmower_order = \"interlaced\"\n"), ws, obj);
    EXPECT_EQ(c.lawnmower_order, cov::LawnmowerOrder::kInterlaced);
    EXPECT_EQ(cov::PlanConfig().lawnmower_order, cov::LawnmowerOrder::kSequential);
}
