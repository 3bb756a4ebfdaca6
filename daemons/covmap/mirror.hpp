// mirror.hpp - an exact subscriber-side copy of covmap's map, rebuilt from
// COVERAGE_TILE messages, that detects lost messages.
//
// Every tile message carries a gap-free sequence number and its batch
// position; a jump in seq (or a batch that starts mid-way) means tiles were
// lost: the mirror flags needs_resync() until a full batch (a resync) has been
// received completely. Tiles are applied even while out of sync (they are
// exact), so the mirror is only ever missing tiles, never holding wrong ones.
#ifndef COV_COVMAP_MIRROR_HPP
#define COV_COVMAP_MIRROR_HPP

#include <cstdint>

#include "cov/coverage_tile_t.hpp"
#include "libcov/cov.h"

namespace cov {

class TileMirror {
  public:
    enum class Result { kApplied, kGap, kInvalid };
    TileMirror() = default;
    ~TileMirror() { cov_grid_destroy(grid_); }
    TileMirror(const TileMirror&) = delete;
    TileMirror& operator=(const TileMirror&) = delete;

    /// Apply one tile message. kGap: applied, but messages were lost before it.
    /// kInvalid: the message is inconsistent (sizes, geometry, range) and was
    /// dropped; the mirror then also needs a resync.
    Result apply(const coverage_tile_t& t);

    const cov_grid_t* grid() const { return grid_; }
    bool needs_resync() const { return needs_resync_; }
    int64_t gaps() const { return gaps_; }
    int64_t applied() const { return applied_; }
    int64_t last_publication() const { return publication_; }
    int64_t next_seq() const { return next_seq_; }
    /// Check against a COVERAGE_STATUS: tiles up to tile_seq_next were sent.
    /// Returns false (and flags a resync) if some were never received.
    bool check_status(int64_t tile_seq_next);

  private:
    bool same_geometry(const coverage_tile_t& t) const;
    cov_grid_t* grid_ = nullptr;
    int64_t next_seq_ = -1;     ///< expected seq (-1: nothing yet)
    int64_t publication_ = -1;
    int32_t batch_next_ = 0;    ///< expected batch_index within publication_
    bool in_full_ = false;      ///< receiving a full batch
    bool needs_resync_ = true;  ///< until a complete full batch arrives
    int64_t gaps_ = 0;
    int64_t applied_ = 0;
};

}  // namespace cov

#endif  // COV_COVMAP_MIRROR_HPP
