// window_folder.hpp - the base map: smoothed windows folded in, with the undo
// journal of the last fold.
//
// When NAV_TRAJECTORY closes window w, the legs of w (and of any older window
// whose trajectory never came: their filtered looks become final) are
// recomputed from the smoothed poses and fused into the base. covnav may
// re-publish the same window extended to a later fix of the same surfacing:
// the fold of w is then redone from the base as it was before w (the undo
// journal: the first content of every tile the fold changed), never added
// twice. A re-publication can be held (defer_redo) so that a window is
// refolded at most once per publication. A window without samples is void
// (covnav reset within it: its poses were wrong by an unknown amount): its
// legs are dropped, never folded with the filtered poses.
//
// The folder reads and writes base tiles only through the grid API, so that a
// tile cache (cold tiles kept compressed) can sit behind the grid. With cold
// tiles, the journal keeps its old contents compressed by the same codec (a
// fold of a 2 km leg journals ~2000 tiles: 64 MB inflated), and the undo
// restores those bytes as cold tiles, inflating none.
#ifndef COV_COVMAP_WINDOW_FOLDER_HPP
#define COV_COVMAP_WINDOW_FOLDER_HPP

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "map_leg.hpp"

namespace cov {

class WindowFolder {
  public:
    /// base: an empty grid of the map's geometry; models must outlive the folder
    WindowFolder(GridPtr base, LookModels &models);
    WindowFolder(const WindowFolder &) = delete;
    WindowFolder &operator=(const WindowFolder &) = delete;

    /// Fold `legs` (time order) of windows <= window_id into the base, the
    /// legs of window_id along the smoothed trajectory tr (time-ordered; empty:
    /// the window is void, a covnav reset, and its legs are dropped). redo: window_id is the last
    /// folded window again; its fold is undone first and its legs folded again with `legs`. Returns
    /// "" or the last grid failure (the base keeps what was applied).
    std::string fold(std::vector<Leg> legs, const std::vector<cov_pose_sample_t> &tr,
                     int64_t window_id, bool redo);
    /// Restore the base as it was before the last fold and return that fold's
    /// legs (empty when there is no journal). Returns "" or a grid failure.
    std::string undo(std::vector<Leg> *legs);

    /// Hold a re-publication of the last window (replaces a held one).
    void defer_redo(std::vector<cov_pose_sample_t> tr);
    bool has_pending_redo() const { return has_pending_redo_; }
    void drop_pending_redo() { has_pending_redo_ = false; }
    /// The held re-publication; has_pending_redo() is false afterwards.
    std::vector<cov_pose_sample_t> take_pending_redo();

    /// Replace the base with a checkpoint's; no journal (its legs are
    /// unknown: no redo). false when the geometry or levels differ.
    bool restore(const cov_grid_t *base, int64_t last_window_id);

    const cov_grid_t *base() const { return base_.get(); }
    /// Compress the base's cold tiles (cov_grid_cool); false on ENOMEM.
    bool cool(int64_t utime) { return cov_grid_cool(base_.get(), utime, nullptr) == COV_OK; }
    int64_t last_window() const { return last_window_; }
    int64_t windows_folded() const { return windows_folded_; }
    /// tiles the last fold (and its undo) wrote, sorted
    const std::vector<size_t> &fold_tiles() const { return fold_tiles_; }
    /// heap bytes of the undo journal
    size_t undo_bytes() const;
    /// The journal holds one entry per marked tile, only of the last fold's
    /// tiles; false and *why otherwise.
    bool check(std::string *why) const;

  private:
    /// A tile's content before the fold: none (it was unallocated), its
    /// values' bytes, or fewer bytes: those compressed by the base's cold codec.
    struct Undo {
        size_t tile = 0;
        std::vector<uint8_t> bytes; ///< empty: it was unallocated
    };
    static void journal_hook(void *ctx, int32_t tx, int32_t ty, const cov_q16_t *old);
    void journal(size_t tile, const cov_q16_t *old);
    void clear_undo();
    std::string fold_leg(const Leg &leg, const std::vector<cov_pose_sample_t> &tr, int64_t window);

    GridPtr base_;
    LookModels &models_;
    size_t tile_values_ = 0;     ///< q16 values per tile
    std::vector<Leg> last_legs_; ///< legs of the last fold, as given to it
    std::vector<size_t> fold_tiles_;
    std::vector<size_t> undone_; ///< tiles the undo before this fold restored
    std::vector<Undo> undo_;
    std::vector<uint8_t> z_scratch_, z_work_; ///< the codec's output bound and work space
    std::vector<uint8_t> undo_mark_;          ///< per tile: in undo_
    std::vector<cov_pose_sample_t> pending_redo_;
    bool has_pending_redo_ = false;
    int64_t last_window_ = -1;
    int64_t windows_folded_ = 0;
};

} // namespace cov

#endif // COV_COVMAP_WINDOW_FOLDER_HPP
