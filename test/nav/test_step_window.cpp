// covnav/step_window: the RTS smoother's gain memo gives the smoothed window of
// a smoother without it, bit for bit, while a surfacing's repeated smoothing
// reuses the gains of the steps that did not change.
#include <gtest/gtest.h>

#include <cmath>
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
// random transition, identity plus f_noise times a standard normal.
Step random_step(std::mt19937_64 &rng, int64_t utime, double f_noise = 0.01) {
    std::normal_distribution<double> n(0.0, 1.0);
    Step s;
    s.utime = utime;
    StateMat A;
    for (int i = 0; i < A.size(); i++)
        A.data()[i] = n(rng);
    s.P_pred = A * A.transpose() + StateMat::Identity();
    s.P_filt = 0.9 * s.P_pred;
    for (int i = 0; i < s.F.size(); i++)
        s.F.data()[i] += f_noise * n(rng);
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
    w.smooth(w.size(), &r.xs, &r.Ps);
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

// A window of n seeded steps from rng.
void fill_window(std::mt19937_64 &rng, int n, StepWindow *w) {
    w->restart(random_step(rng, 0));
    for (int i = 1; i < n; i++)
        w->push(random_step(rng, i));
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
    fill_window(rng, 120, &w);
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
    fill_window(rng, 120, &w);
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

namespace {
// The RTS smoother as written in the textbook, with Eigen's operator* (its
// blocked products for 8 x 8) and no memo: the reference smooth() must match.
Smoothed smooth_reference(const StepWindow &w) {
    const size_t n = static_cast<size_t>(w.size());
    Smoothed r{std::vector<StateVec>(n), std::vector<StateMat>(n)};
    r.xs[n - 1] = w.at(static_cast<int64_t>(n - 1)).x_filt;
    r.Ps[n - 1] = w.at(static_cast<int64_t>(n - 1)).P_filt;
    for (size_t i = n - 1; i-- > 0;) {
        const Step &a = w.at(static_cast<int64_t>(i)), &b = w.at(static_cast<int64_t>(i + 1));
        const StateMat Ct = b.P_pred.ldlt().solve(b.F * a.P_filt);
        const StateMat C = Ct.transpose();
        r.xs[i] = a.x_filt + C * (r.xs[i + 1] - b.x_pred);
        const StateMat P = a.P_filt + C * (r.Ps[i + 1] - b.P_pred) * Ct;
        r.Ps[i] = 0.5 * (P + P.transpose());
    }
    return r;
}
} // namespace

// GIVEN 20 windows of 200 seeded steps with covariances over 6 decades and
//       transitions far from the identity
// WHEN each is smoothed
// THEN the smoothed states and covariances equal the textbook smoother's with
//      Eigen's operator* products, bit for bit (smooth() uses the
//      coefficient-based products, which must sum in the same order).
TEST(StepWindow, SmoothsBitForBitAsTheTextbookProducts) {
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> decade(-3.0, 3.0);
    for (int win = 0; win < 20; win++) {
        StepWindow w(256);
        for (int i = 0; i < 200; i++) {
            Step s = random_step(rng, i, 0.5);
            const double scale = std::pow(10.0, decade(rng));
            s.P_pred *= scale;
            s.P_filt *= scale;
            if (i == 0)
                w.restart(s);
            else
                w.push(s);
        }
        ASSERT_TRUE(SameBits(smooth(w), smooth_reference(w))) << "window " << win;
    }
}
