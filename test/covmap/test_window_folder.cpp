// covmap window folder: the fold of smoothed windows and its undo journal.
#include <gtest/gtest.h>

#include "part_fixture.hpp"
#include "window_folder.hpp"

using namespace covtest;

namespace {

// A folder that folded the first `windows` legs of sv, window k with the
// smoothed poses trs[k].
void fold_windows(cov::WindowFolder &f, const Survey &sv,
                  const std::vector<std::vector<cov_pose_sample_t>> &trs, size_t windows) {
    for (size_t k = 0; k < windows; k++)
        ASSERT_EQ(f.fold({filtered_leg(sv, k)}, trs[k], static_cast<int64_t>(k), false), "");
}

std::vector<std::vector<cov_pose_sample_t>> smoothed(const Survey &sv) {
    std::vector<std::vector<cov_pose_sample_t>> trs;
    for (const auto &w : sv.smoothed)
        trs.push_back(poses_of(w));
    return trs;
}

size_t allocated(const cov_grid_t *g) {
    return cov_grid_tiles_allocated(g);
}

} // namespace

TEST(WindowFolder, UndoRestoresThePreWindowBaseBitForBit) {
    // GIVEN a base with windows 0 and 1 folded, and a fresh folder that
    // folded only window 0
    Survey sv = make_survey(61, 3);
    const auto trs = smoothed(sv);
    Parts parts;
    cov::WindowFolder f(parts.grid(), parts.models), fresh(parts.grid(), parts.models);
    fold_windows(f, sv, trs, 2);
    fold_windows(fresh, sv, trs, 1);
    ASSERT_NE(cov_grid_equal(f.base(), fresh.base()), 1); // window 1 looked at something
    EXPECT_GT(f.undo_bytes(), 0u);
    std::string why;
    EXPECT_TRUE(f.check(&why)) << why;
    // WHEN the last fold is undone
    std::vector<cov::Leg> legs;
    ASSERT_EQ(f.undo(&legs), "");
    // THEN the base is the fresh fold's, bit for bit, its tiles too
    EXPECT_EQ(cov_grid_equal(f.base(), fresh.base()), 1);
    EXPECT_EQ(allocated(f.base()), allocated(fresh.base()));
    // AND the undone fold's legs came back, and the tiles it wrote are listed
    ASSERT_EQ(legs.size(), 1u);
    EXPECT_EQ(legs[0].window_id, 1);
    EXPECT_TRUE(f.check(&why)) << why;
}

TEST(WindowFolder, ARefoldReplacesTheWindowAndIsNeverCountedTwice) {
    // GIVEN windows 0 and 1 folded
    Survey sv = make_survey(62, 2);
    auto trs = smoothed(sv);
    Parts parts;
    cov::WindowFolder f(parts.grid(), parts.models);
    fold_windows(f, sv, trs, 2);
    // WHEN window 1 is re-published moved 5 m east and refolded
    auto moved = trs;
    for (auto &s : moved[1])
        s.x_m += 5.0;
    ASSERT_EQ(f.fold({}, moved[1], 1, true), "");
    // THEN the base equals a fresh fold of window 0 and the moved window 1
    cov::WindowFolder fresh(parts.grid(), parts.models);
    fold_windows(fresh, sv, moved, 2);
    EXPECT_EQ(cov_grid_equal(f.base(), fresh.base()), 1);
    EXPECT_EQ(f.windows_folded(), 2);
    EXPECT_EQ(f.last_window(), 1);
    // AND undoing the refold gives back the base of window 0 alone
    std::vector<cov::Leg> legs;
    cov::WindowFolder only0(parts.grid(), parts.models);
    fold_windows(only0, sv, trs, 1);
    ASSERT_EQ(f.undo(&legs), "");
    EXPECT_EQ(cov_grid_equal(f.base(), only0.base()), 1);
}

TEST(WindowFolder, AHeldRepublicationWaitsAndARestoredBaseHasNoJournal) {
    // GIVEN a folder with window 0 folded
    Survey sv = make_survey(63, 1);
    const auto trs = smoothed(sv);
    Parts parts;
    cov::WindowFolder f(parts.grid(), parts.models);
    fold_windows(f, sv, trs, 1);
    // WHEN a re-publication is held THEN it is kept until taken, once
    f.defer_redo(trs[0]);
    ASSERT_TRUE(f.has_pending_redo());
    EXPECT_EQ(f.take_pending_redo().size(), trs[0].size());
    EXPECT_FALSE(f.has_pending_redo());
    // WHEN the base is restored from a checkpoint of another folder
    cov::WindowFolder other(parts.grid(), parts.models);
    ASSERT_TRUE(other.restore(f.base(), 7));
    // THEN it equals it, with no journal (its legs are unknown: an undo is a no-op)
    EXPECT_EQ(cov_grid_equal(other.base(), f.base()), 1);
    EXPECT_EQ(other.last_window(), 7);
    std::vector<cov::Leg> legs;
    ASSERT_EQ(other.undo(&legs), "");
    EXPECT_TRUE(legs.empty());
    EXPECT_EQ(cov_grid_equal(other.base(), f.base()), 1);
    // AND a grid of another geometry is refused
    cov_grid_config_t gc = parts.gc;
    gc.width_cells = 100;
    cov_grid_t *g = nullptr;
    ASSERT_EQ(cov_grid_create(&gc, &g), COV_OK);
    cov::GridPtr small(g);
    EXPECT_FALSE(other.restore(small.get(), 8));
    EXPECT_EQ(other.last_window(), 7);
}
