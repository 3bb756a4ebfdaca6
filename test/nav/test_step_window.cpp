// covnav/step_window: the RTS smoother's gain memo gives the smoothed window of
// a smoother without it, bit for bit, while a surfacing's repeated smoothing
// reuses the gains of the steps that did not change.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "covnav/step_window.hpp"

using cov::nav::StateMat;
using cov::nav::StateVec;
using cov::nav::Step;
using cov::nav::StepWindow;

namespace {

// A seeded filter-like step: a random SPD P_pred, P_filt = 0.9 P_pred, a
// random near-identity transition.
Step random_step(std::mt19937_64 &rng, int64_t utime) {
    std::normal_distribution<double> n(0.0, 1.0);
    Step s;
    s.utime = utime;
    StateMat A;
    for (int i = 0; i < A.size(); i++)
        A.data()[i] = n(rng);
    s.P_pred = A * A.transpose() + StateMat::Identity();
    s.P_filt = 0.9 * s.P_pred;
    for (int i = 0; i < s.F.size(); i++)
        s.F.data()[i] += 0.01 * n(rng);
    for (int i = 0; i < s.x_pred.size(); i++) {
        s.x_pred(i) = n(rng);
        s.x_filt(i) = s.x_pred(i) + 0.1 * n(rng);
    }
    return s;
}

struct Smoothed {
    std::vector<StateVec> xs;
    std::vector<StateMat> Ps;
};

Smoothed smooth(const StepWindow &w) {
    Smoothed r{std::vector<StateVec>(static_cast<size_t>(w.size())),
               std::vector<StateMat>(static_cast<size_t>(w.size()))};
    w.smooth(&r.xs, &r.Ps);
    return r;
}

// The same window in a fresh StepWindow (an empty memo).
Smoothed smooth_fresh(const StepWindow &w) {
    StepWindow f(256);
    f.restart(w.at(0));
    for (int64_t i = 1; i < w.size(); i++)
        f.push(w.at(i));
    Smoothed r = smooth(f);
    EXPECT_EQ(f.gains_reused(), 0);
    return r;
}

::testing::AssertionResult SameBits(const Smoothed &a, const Smoothed &b) {
    if (a.xs.size() != b.xs.size())
        return ::testing::AssertionFailure() << "sizes " << a.xs.size() << " vs " << b.xs.size();
    for (size_t i = 0; i < a.xs.size(); i++)
        if (std::memcmp(a.xs[i].data(), b.xs[i].data(), sizeof(StateVec)) != 0 ||
            std::memcmp(a.Ps[i].data(), b.Ps[i].data(), sizeof(StateMat)) != 0)
            return ::testing::AssertionFailure() << "step " << i << " differs";
    return ::testing::AssertionSuccess();
}

} // namespace

// GIVEN a window of 120 seeded steps, smoothed once
// WHEN 10 fixes follow, each adding 2 steps and smoothing the whole window
//      again (as a surfacing does), and then an old step's P_filt is changed
// THEN every smoothing equals a fresh smoother's over the same steps, bit for
//      bit; the repeated ones reuse all but the new steps' gains; the two
//      gains that read the changed step are computed again, not reused.
TEST(StepWindow, GainMemoSmoothsBitForBitAsWithoutIt) {
    std::mt19937_64 rng(11);
    StepWindow w(256);
    w.restart(random_step(rng, 0));
    for (int i = 1; i < 120; i++)
        w.push(random_step(rng, i));
    ASSERT_TRUE(SameBits(smooth(w), smooth_fresh(w)));
    EXPECT_EQ(w.gains_computed(), 119);
    for (int fix = 0; fix < 10; fix++) {
        w.push(random_step(rng, 200 + 2 * fix));
        w.push(random_step(rng, 201 + 2 * fix));
        const int64_t before = w.gains_computed();
        ASSERT_TRUE(SameBits(smooth(w), smooth_fresh(w))) << "fix " << fix;
        EXPECT_EQ(w.gains_computed() - before, 2) << "fix " << fix; // the new pairs only
    }
    EXPECT_EQ(w.gains_reused(), 10 * 119 + 2 * (0 + 1 + 2 + 3 + 4 + 5 + 6 + 7 + 8 + 9));
    w.edit(40).P_filt(0, 0) *= 1.5;
    const int64_t before = w.gains_computed();
    ASSERT_TRUE(SameBits(smooth(w), smooth_fresh(w))) << "after a change of step 40";
    EXPECT_EQ(w.gains_computed() - before, 2); // the pairs (39, 40) and (40, 41)
}

// GIVEN a window of 120 seeded steps, smoothed once
// WHEN a new window begins at step 50 (drop_before) and is smoothed again
// THEN the smoothing equals a fresh smoother's, bit for bit, and every gain of
//      the 69 kept pairs is taken from the memo (it moved with its steps).
TEST(StepWindow, GainMemoFollowsTheStepsAcrossDropBefore) {
    std::mt19937_64 rng(12);
    StepWindow w(256);
    w.restart(random_step(rng, 0));
    for (int i = 1; i < 120; i++)
        w.push(random_step(rng, i));
    smooth(w);
    const int64_t computed = w.gains_computed(), reused = w.gains_reused();
    w.drop_before(50);
    ASSERT_EQ(w.size(), 70);
    ASSERT_TRUE(SameBits(smooth(w), smooth_fresh(w)));
    EXPECT_EQ(w.gains_computed() - computed, 0);
    EXPECT_EQ(w.gains_reused() - reused, 69);
}

// GIVEN a window of capacity 16, smoothed after every push
// WHEN 60 steps are pushed (the full buffer merges prediction-only pairs, so
//      steps move and merged ones change)
// THEN every smoothing equals a fresh smoother's over the same steps, bit for
//      bit: no gain of a merged or moved pair is reused wrongly.
TEST(StepWindow, GainMemoStaysExactThroughMerges) {
    std::mt19937_64 rng(13);
    StepWindow w(16);
    w.restart(random_step(rng, 0));
    for (int i = 1; i < 60; i++) {
        w.push(random_step(rng, i));
        ASSERT_TRUE(SameBits(smooth(w), smooth_fresh(w))) << "push " << i;
    }
    EXPECT_GT(w.merges(), 0);
    EXPECT_GT(w.gains_reused(), 0);
}
