// The planner strategies behind PlanCore: each chooses exactly the tracks the
// single-function planner chose on a constructed closed loop, the adaptive
// choice is the feasible maximum of B (eq. 32) under the no-gap check (33),
// the baselines' legs follow from their spacing, and the factory refuses an
// unknown planner naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cov/common/core_status.hpp"
#include "cov/common/toml_table.hpp"
#include "leg_geometry.hpp"
#include "plan_config.hpp"
#include "plan_core.hpp"
#include "plan_scenario.hpp"

namespace {

using plan_test::Step;

// What the planner gave on run_scenario() before it was split into strategies
// (printed with %.17g): the split must not change a single choice.
// Adaptive, 10 m drift, confident stop rule: every phase occurs.
const Step kAdaptiveGolden[] = {
    {0, 22.25, 10947.942689565982, 0.98681362954191287, -10, 55,
     "sweep: max EER d=22.2 m, B=10948 bits, area-behind mean 0.9868"},
    {0, 19.25, 5556.9029884745587, 0.99258072716807488, 90, 46,
     "gap revisit: x 0.0..10.5 m, d=19.2 m, predicted gap mean 0.9926, B=5557 bits"},
    {0, 10.25, 2574.1398294781966, 0.99384961356310986, -10, 46,
     "gap revisit: x 1.5..10.5 m, d=10.2 m, predicted gap mean 0.9938, B=2574 bits"},
    {0, 70.75, 6163.5936142268802, 0.98587284073194037, 90, 45,
     "sweep: max EER d=70.8 m, B=6164 bits, area-behind mean 0.9859"},
    {0, 72.75, 7789.4097089876059, 0.94021244319149733, -10, 45,
     "sweep (33 relaxed): max EER d=72.8 m, B=7789 bits, area-behind mean 0.9402"},
    {0, 82.25, 1892.1565074098608, 0.99456422795261712, 90, 46,
     "gap revisit: x 54.5..61.0 m, d=82.2 m, predicted gap mean 0.9946, B=1892 bits"},
    {0, 87.75, 3435.9345380708419, 0.99471159149664179, -10, 45,
     "sweep: max EER d=87.8 m, B=3436 bits, area-behind mean 0.9947"},
    {0, 100.25, 183.81809780193717, 0.994990083488282, 90, 45,
     "sweep: max EER d=100.2 m, B=184 bits, area-behind mean 0.9950"},
    {0, 122.75, 131.18540338825323, 0.99482524226017066, -10, 45,
     "sweep: max EER d=122.8 m, B=131 bits, area-behind mean 0.9948"},
    {0, 124.75, 1.9199672817908604, 0.99499159585657448, 90, 45,
     "sweep: max EER d=124.8 m, B=2 bits, area-behind mean 0.9950"},
    {0, 126.75, 0.04174753050909974, 0.99498438533541278, -10, 45,
     "sweep: max EER d=126.8 m, B=0 bits, area-behind mean 0.9950"},
    {0, 134.75, 0.29402428503901568, 0.9949914020798345, 90, 45,
     "sweep: max EER d=134.8 m, B=0 bits, area-behind mean 0.9950"},
    {0, 12.25, 53.374242165433181, 1, -10, 40,
     "cleanup: max EER d=12.2 m, B=53 bits, area-behind mean 1.0000"},
    {1, 0, 0, 0, 0, 0, "objective met (confident)"},
};
template <size_t N>
testing::AssertionResult same_steps(const std::vector<Step> &got, const Step (&want)[N]) {
    if (got.size() != N)
        return testing::AssertionFailure() << got.size() << " decisions, want " << N;
    for (size_t i = 0; i < N; i++) {
        const Step &g = got[i], &w = want[i];
        // offsets are cell centres or sums of the spacing: exact; B and the
        // strip mean are sums of doubles in a fixed order: exact up to printing
        const bool same = g.done == w.done && g.offset_m == w.offset_m &&
                          std::fabs(g.benefit_bits - w.benefit_bits) <= 1e-9 * w.benefit_bits &&
                          std::fabs(g.area_mean - w.area_mean) <= 1e-15 &&
                          g.start_y_m == w.start_y_m && g.candidates == w.candidates &&
                          g.reason == w.reason;
        if (!same)
            return testing::AssertionFailure()
                   << "decision " << i << ": got d=" << g.offset_m << " B=" << g.benefit_bits
                   << " area=" << g.area_mean << " candidates=" << g.candidates << " '" << g.reason
                   << "', want d=" << w.offset_m << " B=" << w.benefit_bits
                   << " area=" << w.area_mean << " candidates=" << w.candidates << " '" << w.reason
                   << "'";
    }
    return testing::AssertionSuccess();
}

bool starts_with(const std::string &s, const char *p) {
    return s.rfind(p, 0) == 0;
}

std::string one_decimal(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
}

} // namespace

TEST(AdaptivePlanner, ChoosesTheTracksThePlannerChoseBeforeTheSplit) {
    // GIVEN the constructed loop with a 10 m compass-bias drift and the confident stop rule
    // WHEN the adaptive strategy decides until done
    const std::vector<Step> got =
        plan_test::run_scenario(cov::PlannerKind::kAdaptive, 10.0, 30, cov::StopRule::kConfident);
    // THEN every decision is the one the single-function planner took
    EXPECT_TRUE(same_steps(got, kAdaptiveGolden));
    // AND the loop went through every phase: gap revisit, sweep, relaxed sweep, cleanup
    for (const char *phase : {"gap revisit:", "sweep:", "sweep (33 relaxed):", "cleanup:"})
        EXPECT_TRUE(std::any_of(got.begin(), got.end(), [&](const Step &s) {
            return starts_with(s.reason, phase);
        })) << phase;
}

TEST(AdaptivePlanner, EverySweepTrackMeetsTheNoGapCheckAndOnlyRelaxedOnesMissIt) {
    // GIVEN the same loop
    const cov::PlanConfig p =
        plan_test::scenario_config(cov::PlannerKind::kAdaptive, cov::StopRule::kConfident);
    const std::vector<Step> got =
        plan_test::run_scenario(cov::PlannerKind::kAdaptive, 10.0, 30, cov::StopRule::kConfident);
    ASSERT_FALSE(got.empty());
    for (const Step &s : got) {
        // THEN a sweep track's predicted strip meets w_avg (33); a relaxed one does not
        if (starts_with(s.reason, "sweep:")) {
            EXPECT_GE(s.area_mean, p.objective.w_avg) << s.reason;
        }
        if (starts_with(s.reason, "sweep (33 relaxed):")) {
            EXPECT_LT(s.area_mean, p.objective.w_avg) << s.reason;
        }
    }
}

TEST(AdaptivePlanner, FirstTrackIsTheFeasibleMaximumOfB) {
    // GIVEN an empty map, a planner and an independent probe of the same config
    const cov::PlanConfig p = plan_test::scenario_config(cov::PlannerKind::kAdaptive);
    cov::PlanCore plan(p), probe(p);
    cov::CurvePtr curve;
    {
        cov_curve_t *c = nullptr;
        ASSERT_EQ(cov_curve_preset(p.curve.c_str(), &c), COV_OK);
        curve.reset(c);
    }
    cov_grid_t *g = nullptr;
    cov_lookmodel_t *lm = nullptr;
    ASSERT_TRUE(plan_test::scenario_map(p, curve.get(), &g, &lm));
    cov::GridPtr grid(g);
    cov::LookModelPtr look(lm);
    // WHEN the planner decides the first track (heading north)
    const cov::PlanDecision d = plan.decide(g, 0, -p.run_in_m);
    ASSERT_FALSE(d.done) << d.reason;
    // THEN its B and (33) mean are what a single evaluation of that offset gives
    double B = 0, area = 0, n = 0;
    ASSERT_TRUE(probe.evaluate(g, d.offset_m, true, &B, &area, &n));
    EXPECT_NEAR(d.benefit_bits, B, 1e-9 * B);
    EXPECT_NEAR(d.predicted_area_mean, area, 1e-12);
    EXPECT_GE(area, p.objective.w_avg); // the no-gap check holds
    // AND no feasible offset of the sweep window (the coarse candidates) has a larger B
    const double reach = cov_curve_reach_m(curve.get());
    const cov_grid_config_t *gc = cov_grid_config(g);
    int feasible = 0;
    for (double x : cov::LegGeometry::offsets(*gc, -0.5 * reach, 2.0 * reach, p.candidate_step_m)) {
        double b = 0, a = 0, cells = 0;
        ASSERT_TRUE(probe.evaluate(g, x, true, &b, &a, &cells));
        if (a < p.objective.w_avg)
            continue;
        feasible++;
        EXPECT_LE(b, d.benefit_bits * (1 + 1e-12)) << "d=" << x << " has B=" << b;
    }
    EXPECT_GT(feasible, 3);
}

TEST(LawnmowerPlanner, FliesItsSpacingEdgeToEdge) {
    // GIVEN the constructed loop, no drift
    const cov::PlanConfig p = plan_test::scenario_config(cov::PlannerKind::kLawnmower);
    const cov::PlanCore plan(p);
    const double s = plan.lawnmower_spacing_m();
    // WHEN the lawnmower decides until done
    const std::vector<Step> got = plan_test::run_scenario(cov::PlannerKind::kLawnmower, 0.0, 30);
    // THEN its legs are 0, s, 2s, ... and the east edge, alternating ends
    const int n = static_cast<int>(std::ceil(120.0 / s - 1e-9)) + 1;
    ASSERT_EQ(got.size(), static_cast<size_t>(n + 1));
    for (int i = 0; i < n; i++) {
        EXPECT_EQ(got[static_cast<size_t>(i)].offset_m, std::min(i * s, 120.0)) << i;
        EXPECT_EQ(got[static_cast<size_t>(i)].start_y_m, i % 2 ? 90.0 : -10.0) << i;
    }
    EXPECT_TRUE(got.back().done);
    // AND each reason says which leg of how many, at which spacing
    EXPECT_EQ(got[1].reason,
              "lawnmower leg 2/" + std::to_string(n) + " spacing " + one_decimal(s) + " m");
    EXPECT_EQ(got.back().reason, "all " + std::to_string(n) + " planned legs flown");
}

TEST(OverlapPlanner, NarrowsTheSpacingByTwiceTheDrift) {
    // GIVEN the overlap baseline, 6 m of drift per side
    const cov::PlanConfig p = plan_test::scenario_config(cov::PlannerKind::kOverlap);
    const cov::PlanCore plan(p);
    const double s = plan.lawnmower_spacing_m() - 2.0 * p.overlap_drift_m;
    EXPECT_EQ(plan.overlap_spacing_m(), s);
    // WHEN it decides until done
    const std::vector<Step> got = plan_test::run_scenario(cov::PlannerKind::kOverlap, 0.0, 30);
    // THEN its legs are 0, s, 2s, ... and the east edge, named as overlap legs
    const int n = static_cast<int>(std::ceil(120.0 / s - 1e-9)) + 1;
    ASSERT_EQ(got.size(), static_cast<size_t>(n + 1));
    for (int i = 0; i < n; i++)
        EXPECT_EQ(got[static_cast<size_t>(i)].offset_m, std::min(i * s, 120.0)) << i;
    EXPECT_EQ(got[0].reason,
              "overlap leg 1/" + std::to_string(n) + " spacing " + one_decimal(s) + " m");
}

TEST(PlannerFactory, RefusesAnUnknownPlannerNameNamingItAndTheAllowedOnes) {
    // GIVEN a name that is no planner WHEN it is parsed THEN ConfigError names it and the choices
    try {
        cov::planner_from_name("zigzag");
        FAIL() << "no ConfigError";
    } catch (const cov::ConfigError &e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("'zigzag'"), std::string::npos) << m;
        EXPECT_NE(m.find("adaptive, lawnmower, overlap"), std::string::npos) << m;
    }
    // AND each planner's name parses back to it
    for (cov::PlannerKind k :
         {cov::PlannerKind::kAdaptive, cov::PlannerKind::kLawnmower, cov::PlannerKind::kOverlap})
        EXPECT_EQ(cov::planner_from_name(cov::planner_name(k)), k);
}

TEST(PlannerFactory, TheConfigFileRefusesAnUnknownPlannerNamingIt) {
    // GIVEN [plan] planner = "zigzag" WHEN the config is loaded THEN ConfigError names it
    const toml::table root = cov::parse_toml_string("[plan]\nplanner = \"zigzag\"\n");
    try {
        cov::load_plan_config(root, {0, 0, 10, 0, 10, 10}, cov_objective_t{0.9, 0.95, 0.95, 0.985});
        FAIL() << "no ConfigError";
    } catch (const cov::ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("zigzag"), std::string::npos) << e.what();
    }
}

TEST(PlannerFactory, ThePlannerHostRefusesAKindWithNoStrategy) {
    // GIVEN a planner kind outside the enum's names
    cov::PlanConfig p = plan_test::scenario_config(cov::PlannerKind::kAdaptive);
    p.planner = static_cast<cov::PlannerKind>(7);
    // WHEN the core is built THEN ConfigError names the planner key
    try {
        cov::PlanCore core(p);
        FAIL() << "no ConfigError";
    } catch (const cov::ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("planner = 7"), std::string::npos) << e.what();
    }
}

TEST(PlanCoreConfig, ConstructionThrowsConfigErrorNamingKeyAndValue) {
    // GIVEN configs with one bad value each WHEN the core is built THEN the message names it
    struct Bad {
        void (*set)(cov::PlanConfig *);
        const char *want;
    };
    const Bad bad[] = {
        {[](cov::PlanConfig *p) { p->confidence = 1.5; }, "confidence = 1.5"},
        {[](cov::PlanConfig *p) { p->candidate_step_m = 0; }, "candidate_step_m = 0 m"},
        {[](cov::PlanConfig *p) { p->curve = "no-such-seabed"; }, "curve = 'no-such-seabed'"},
        {[](cov::PlanConfig *p) {
             p->workspace_xy_m = {0, 0, 1};
         },
         "workspace = 3 coordinates"},
    };
    for (const Bad &b : bad) {
        cov::PlanConfig p = plan_test::scenario_config(cov::PlannerKind::kAdaptive);
        b.set(&p);
        EXPECT_THROW(
            {
                try {
                    cov::PlanCore core(p);
                } catch (const cov::ConfigError &e) {
                    EXPECT_NE(std::string(e.what()).find(b.want), std::string::npos) << e.what();
                    throw;
                }
            },
            cov::ConfigError)
            << b.want;
    }
}
