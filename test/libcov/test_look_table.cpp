// test_look_table.cpp — libcov/src/look_table.c through libcov/look.h: the
// conservative look tables of the pass kernel. Each table entry must be an
// upper bound of the exact miss M_k over its whole (mu, sigma) bin (look.h
// proves it); these tests check the bound at random points and at the corners
// of every bin of many rows, show that a table of bin-centre values (no bound)
// is caught by the same check, and check the fallbacks (sigma outside the
// rows, mu beyond the swath) and thread safety.
#include "support.hpp"

#include <cstdio>
#include <thread>

using namespace covtest;

namespace {

constexpr double kDmu = 1.0 / COV_LOOK_TABLE_MU_BINS_PER_M;
constexpr double kDs = 1.0 / COV_LOOK_TABLE_SIGMA_BINS_PER_M;
// Rows checked: every kStride-th (more under the sanitizers' slower build).
constexpr int kStride = kHeavyScale < 1.0 ? 97 : 31;

struct BinCheck {
    long bins = 0, points = 0;
    long violations = 0;   // points where the entry is below the exact miss
    double worst = 0.0;    // largest exact - entry over the violations
    double max_loss = 0.0; // largest entry - exact (how loose the bound is)
    std::string first;     // where the first violation was
};

// Check one bin's K values `entry` against the exact miss at the bin's four
// corners and `n_random` random points of the closed bin [m0, m0 + dmu] x
// [s0, s0 + ds].
void check_bin(const cov_lookmodel_t *lm, int k, double m0, double s0, const cov_q16_t *entry,
               int n_random, std::mt19937_64 &rng, BinCheck &bc) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    bc.bins++;
    for (int p = 0; p < 4 + n_random; p++) {
        const double mu = m0 + (p < 4 ? (p & 1) * kDmu : u(rng) * kDmu);
        const double s = s0 + (p < 4 ? (p >> 1) * kDs : u(rng) * kDs);
        double m[COV_K_MAX];
        ASSERT_EQ(cov_look_miss_exact(lm, mu, s, m), COV_OK);
        bc.points++;
        bool below = false;
        for (int i = 0; i < k; i++) {
            const double e = cov_q16_to_miss(entry[i]);
            if (e < m[i]) {
                if (!below && bc.violations++ == 0) {
                    std::ostringstream w;
                    w << "mu=" << mu << " sigma=" << s << " level " << i << ": entry " << e
                      << " < exact " << m[i];
                    bc.first = w.str();
                }
                below = true;
                bc.worst = std::max(bc.worst, m[i] - e);
            } else {
                bc.max_loss = std::max(bc.max_loss, e - m[i]);
            }
        }
    }
}

// The bins of one table row (sigma in [s0, s0 + ds]) over mu in [lo, hi).
void check_row(const cov_lookmodel_t *lm, int k, double s0, double lo, double hi, bool centre,
               int n_random, std::mt19937_64 &rng, BinCheck &bc) {
    for (double m0 = std::floor(lo / kDmu) * kDmu; m0 < hi; m0 += kDmu) {
        cov_q16_t q[COV_K_MAX];
        if (centre) // what a table without the bound would hold: the centre's look
            ASSERT_EQ(cov_look_miss_q16(lm, m0 + kDmu / 2, s0 + kDs / 2, q), COV_OK);
        else // (m0, s0) is the bin's lower corner: its table entry is the bin's
            ASSERT_EQ(cov_look_miss_q16_table(lm, m0, s0, q), COV_OK);
        check_bin(lm, k, m0, s0, q, n_random, rng, bc);
        if (bc.violations > 0 && !centre)
            return;
    }
}

// GIVEN the cobble, sand and clay presets and the two CSV curves, K = 16 with
//      the mission thresholds 0.9 and 0.985 and the curve's peak as levels
// WHEN every bin of every 31st table row (sigma 0.25 .. 32 m, and the last row)
//      is checked at its 4 corners and 2 random points against the exact miss
// THEN no entry is ever below the exact miss (the table never claims more
//      coverage than the look), AND the same check on a table of bin-centre
//      looks (cov_look_miss_q16 at the bin centre: no bound) finds violations,
//      so the check can fail.
TEST(LookTable, EntryBoundsExactMissOverEveryBin) {
    std::mt19937_64 rng(0x7AB1E5EEDull);
    const char *curves[] = {"cobble-10m", "sand-10m", "clay-10m", "symmetric_rock.csv",
                            "signed_pdetect.csv"};
    BinCheck table, centre;
    for (const char *name : curves) {
        Curve c = std::strstr(name, ".csv") ? load_csv(name) : preset(name);
        ASSERT_TRUE(c);
        const cov_levels_t lv = default_levels(16, {0.9, 0.985, cov_curve_peak(c.get())});
        LookModel lm = make_lookmodel(c.get(), lv);
        ASSERT_TRUE(lm);
        const double R = cov_curve_reach_m(c.get());
        const int r0 = COV_LOOK_TABLE_SIGMA_MIN_BIN, r1 = COV_LOOK_TABLE_SIGMA_END_BIN;
        int idx = 0;
        for (int r = r0; r < r1; r += (r + kStride < r1 ? kStride : std::max(1, r1 - 1 - r))) {
            const double s0 = r * kDs, ext = R + 5.0 * (s0 + kDs);
            check_row(lm.get(), 16, s0, -ext, ext, false, 2, rng, table);
            ASSERT_EQ(table.violations, 0) << name << ": " << table.first;
            if (idx++ % 3 == 0)
                check_row(lm.get(), 16, s0, -ext, ext, true, 2, rng, centre);
        }
    }
    EXPECT_GT(table.bins, 100000L);
    EXPECT_GT(centre.violations, 0L) << "the check cannot tell a bound from a bin-centre value";
    std::printf("[ MEASURE  ] look table: %ld bins, %ld points, 0 below exact, loosest entry %.4f "
                "above exact; bin-centre table: %ld of %ld points below exact (worst by %.4f)\n",
                table.bins, table.points, table.max_loss, centre.violations, centre.points,
                centre.worst);
}

// GIVEN 250 look models (random curves, symmetric and signed, the presets, the
//      CSVs; random K and levels) and 400 random looks each: sigma in 4 random
//      table rows, or beyond the rows on either side, mu near a
//      superlevel endpoint or anywhere across and past the swath
// WHEN the table look (cov_look_miss_q16_table) is compared with the exact
//      miss (cov_look_miss_exact)
// THEN the table miss is >= the exact miss at every level and non-decreasing
//      in k; outside the rows it equals cov_look_miss_q16; 4.5 sigma beyond
//      the lowest level's hull it is COV_Q16_ONE.
TEST(LookTable, RandomLooksNeverBelowExact) {
    std::mt19937_64 rng(0x5EED7AB1Eull);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const char *const *names = cov_curve_preset_names();
    long looks = 0, in_rows = 0, fallback = 0;
    for (int model = 0; model < 250; model++) {
        const int pick = model % 5;
        Curve c = pick < 2    ? random_curve(rng)
                  : pick == 2 ? preset(names[rng() % 3])
                              : load_csv(pick == 3 ? "symmetric_rock.csv" : "signed_pdetect.csv");
        ASSERT_TRUE(c);
        const int k = COV_K_MIN + (int)(rng() % (COV_K_MAX - COV_K_MIN + 1));
        std::vector<double> must;
        for (int j = (int)(rng() % 4); j > 0; j--)
            must.push_back(0.5 + 0.5 * u(rng));
        const cov_levels_t lv = default_levels(k, must);
        LookModel lm = make_lookmodel(c.get(), lv);
        if (!lm)
            continue; // a random table too ragged for the model (refused, tested elsewhere)
        std::vector<double> ends;
        double lo[COV_CURVE_MAX_POINTS], hi[COV_CURVE_MAX_POINTS];
        const size_t n = cov_curve_superlevel(c.get(), lv.w[0], lo, hi, COV_CURVE_MAX_POINTS);
        for (size_t j = 0; j < n && j < COV_CURVE_MAX_POINTS; j++) {
            ends.push_back(lo[j]);
            ends.push_back(hi[j]);
        }
        const double R = std::max(cov_curve_reach_m(c.get()), 1.0);
        // 4 table rows per model (a row is built on first use, ~1 ms) and,
        // one look in 8, a sigma outside the rows (0.05 .. 0.25 m or 32 .. 60 m)
        double row_s[4];
        for (double &rs : row_s)
            rs = (COV_LOOK_TABLE_SIGMA_MIN_BIN +
                  (int)(rng() % (COV_LOOK_TABLE_SIGMA_END_BIN - COV_LOOK_TABLE_SIGMA_MIN_BIN))) *
                 kDs;
        for (int it = 0; it < 400; it++) {
            const double sigma = it % 8 == 7
                                     ? (u(rng) < 0.5 ? 0.05 + 0.2 * u(rng) : 32 + 28 * u(rng))
                                     : row_s[rng() % 4] + kDs * u(rng);
            const double mu = !ends.empty() && u(rng) < 0.5
                                  ? ends[rng() % ends.size()] + gauss(rng) * 2.0 * sigma
                                  : (-1.5 + 3.0 * u(rng)) * (R + 6.0 * sigma);
            double m[COV_K_MAX];
            cov_q16_t q[COV_K_MAX], f[COV_K_MAX];
            ASSERT_EQ(cov_look_miss_exact(lm.get(), mu, sigma, m), COV_OK);
            ASSERT_EQ(cov_look_miss_q16_table(lm.get(), mu, sigma, q), COV_OK);
            ASSERT_EQ(cov_look_miss_q16(lm.get(), mu, sigma, f), COV_OK);
            std::ostringstream where;
            where << "model " << model << " k=" << k << " mu=" << mu << " sigma=" << sigma;
            ASSERT_TRUE(Q16NotAboveExact(q, m, k, where.str()));
            for (int i = 1; i < k; i++)
                ASSERT_LE(q[i - 1], q[i]) << where.str() << " level " << i << ": not monotone";
            const bool rows =
                sigma >= COV_LOOK_TABLE_SIGMA_MIN_M && sigma < COV_LOOK_TABLE_SIGMA_MAX_M;
            in_rows += rows;
            if (!rows) {
                fallback++;
                for (int i = 0; i < k; i++)
                    ASSERT_EQ(q[i], f[i]) << where.str() << " outside the rows: not the q16 look";
            }
            const bool far =
                n > 0 && (mu < *std::min_element(ends.begin(), ends.end()) - 4.6 * sigma - kDmu ||
                          mu > *std::max_element(ends.begin(), ends.end()) + 4.6 * sigma + kDmu);
            for (int i = 0; far && i < k; i++)
                ASSERT_EQ(q[i], COV_Q16_ONE) << where.str() << " far: not ONE";
            looks++;
        }
    }
    EXPECT_GE(looks, 90000L);
    EXPECT_GT(fallback, 10000L);
    std::printf("[ MEASURE  ] table vs exact: %ld looks (%ld in the table's rows, %ld fallbacks), "
                "none below exact\n",
                looks, in_rows, fallback);
}

// GIVEN one look model shared by two threads, each querying the same 20,000
//      (mu, sigma) over many rows that neither has built yet
// WHEN both race to build the rows
// THEN both see exactly the entries a fresh single-threaded model gives.
TEST(LookTable, SharedModelIsThreadSafe) {
    Curve c = preset("cobble-10m");
    const cov_levels_t lv = default_levels(16, {0.9, 0.985});
    LookModel shared = make_lookmodel(c.get(), lv), alone = make_lookmodel(c.get(), lv);
    ASSERT_TRUE(shared && alone);
    std::vector<std::pair<double, double>> pts;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 20000; i++)
        pts.emplace_back(-60.0 + 120.0 * u(rng), 0.25 + 12.0 * u(rng));
    std::vector<cov_q16_t> a(pts.size() * 16), b(pts.size() * 16), ref(pts.size() * 16);
    auto run = [&](std::vector<cov_q16_t> *out) {
        for (size_t i = 0; i < pts.size(); i++)
            cov_look_miss_q16_table(shared.get(), pts[i].first, pts[i].second, &(*out)[i * 16]);
    };
    std::thread t1(run, &a), t2(run, &b);
    t1.join();
    t2.join();
    for (size_t i = 0; i < pts.size(); i++)
        ASSERT_EQ(cov_look_miss_q16_table(alone.get(), pts[i].first, pts[i].second, &ref[i * 16]),
                  COV_OK);
    EXPECT_EQ(a, ref);
    EXPECT_EQ(b, ref);
}

// GIVEN bad arguments WHEN a table look is asked for THEN COV_EINVAL, as
// cov_look_miss_q16.
TEST(LookTable, RejectsBadArguments) {
    Curve c = preset("cobble-10m");
    LookModel lm = make_lookmodel(c.get(), default_levels(16));
    cov_q16_t q[COV_K_MAX];
    EXPECT_EQ(cov_look_miss_q16_table(nullptr, 1.0, 1.0, q), COV_EINVAL);
    EXPECT_EQ(cov_look_miss_q16_table(lm.get(), 1.0, 1.0, nullptr), COV_EINVAL);
    EXPECT_EQ(cov_look_miss_q16_table(lm.get(), NAN, 1.0, q), COV_EINVAL);
    EXPECT_EQ(cov_look_miss_q16_table(lm.get(), 1.0, -1.0, q), COV_EINVAL);
    EXPECT_EQ(cov_look_miss_q16_table(lm.get(), 1.0, INFINITY, q), COV_EINVAL);
}

// GIVEN finite looks far beyond the swath (|mu| up to 1e300, sigma in the rows)
// WHEN the table look is asked for THEN every level is COV_Q16_ONE (and no huge
// mu is ever cast to an integer: UBSan would flag it).
TEST(LookTable, FarLooksTellNothing) {
    Curve c = preset("cobble-10m");
    LookModel lm = make_lookmodel(c.get(), default_levels(16));
    cov_q16_t q[COV_K_MAX];
    for (const double mu : {-1e300, -1e19, -500.0, 500.0, 1e19, 1e300})
        for (const double sigma : {0.25, 3.0, 31.9}) {
            ASSERT_EQ(cov_look_miss_q16_table(lm.get(), mu, sigma, q), COV_OK);
            for (int k = 0; k < 16; k++)
                ASSERT_EQ(q[k], COV_Q16_ONE) << "mu " << mu << " sigma " << sigma << " level " << k;
        }
}

} // namespace
