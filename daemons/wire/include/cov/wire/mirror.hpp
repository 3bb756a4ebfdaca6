// mirror.hpp - an exact subscriber-side copy of covmap's map, rebuilt from
// COVERAGE_TILE messages, that detects lost messages and repairs them tile by
// tile.
//
// Per-tile repair (check_status()). Every tile
// carries its VERSION (the publication at which its content last changed) and
// the map's EPOCH (one per covmap process); every COVERAGE_STATUS carries the
// table of all tile versions of that publication. Comparing the versions it
// holds with the latest table, the mirror knows exactly which tiles it lacks
// or holds stale (missing_tiles()), asks for just those (repair_request():
// a cov.coverage_resync_t for COVERAGE_RESYNC), and clears by itself the tiles
// the table no longer lists (they are all ones). It is exact() only when
// every listed tile is held at exactly its version, nothing else is held, and
// no tile newer than the table (a later publication, seq >= tile_seq_next) has
// arrived. Under random loss of tiles, requests and answers, a few rounds of
// request and answer converge; a full batch never has to arrive complete.
//
// A tile of a payload format this build does not read (coverage_tile_t.
// format_version outside kOldestFormatVersion..FORMAT_VERSION), of an encoding
// its format does not define, or one that is inconsistent, is refused and
// counted; the next table then names it missing. Tiles are applied while
// inexact (they are exact), so the mirror is only ever missing tiles or
// holding older versions, never wrong ones; an older version of a tile than
// the one held is ignored.
// The tile seq numbers only count loss events (gaps()); they steer nothing.
#ifndef COV_WIRE_MIRROR_HPP
#define COV_WIRE_MIRROR_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cov/coverage_resync_t.hpp"
#include "cov/coverage_status_t.hpp"
#include "cov/coverage_tile_t.hpp"
#include "cov/wire/tile_codec.hpp"
#include "libcov/cov.h"
#include "libcov/handles.hpp"

namespace cov {

class TileMirror {
  public:
    enum class Result { kApplied, kGap, kInvalid };
    /// Tiles named in one request at most (a 16 KiB message); the rest are
    /// asked for in the next one.
    static constexpr size_t kMaxRequestTiles = 4096;

    TileMirror() = default;
    TileMirror(const TileMirror &) = delete;
    TileMirror &operator=(const TileMirror &) = delete;

    /// Apply one tile message. kGap: applied, but its seq jumped (messages were
    /// lost before it). kInvalid: refused, nothing changed (another format
    /// version, inconsistent sizes, geometry or range, a corrupt payload);
    /// last_error() says why, and the next table names the tile missing.
    Result apply(const coverage_tile_t &t);

    /// Compare with a COVERAGE_STATUS and its tile table (see above): tiles
    /// the table does not list are cleared, the missing and stale ones
    /// counted. Returns exact(). A status of an older epoch is ignored; a
    /// newer epoch (covmap restarted) empties the mirror. An undecodable
    /// table leaves the mirror inexact (the request is then a full one).
    bool check_status(const coverage_status_t &s);
    /// Keep the tiles compressed in memory (grid.h's cold tiles: the same
    /// values, fewer bytes), through codec, with a cache of cache_tiles
    /// inflated ones (0: grid.h's default): each received tile is compressed
    /// as it is stored, and what stays inflated (a tile that does not shrink,
    /// a cleared one) goes cold after after_us of message time (cooled at each
    /// status, every after_us / 8). For the grids made from then on (call it
    /// before the first tile). after_us <= 0: off.
    void set_cold(const cov_tile_codec_t *codec, int64_t after_us, int32_t cache_tiles = 0) {
        cold_codec_ = after_us > 0 ? codec : nullptr;
        cold_after_us_ = after_us;
        cold_cache_tiles_ = cache_tiles;
    }
    /// Whether received tiles are kept compressed (set_cold).
    bool cold() const { return cold_codec_ != nullptr; }
    /// The mirror equals the map of the latest status (see above).
    bool exact() const;
    /// The request that repairs the mirror: the missing and stale tiles of
    /// the latest table (at most max_tiles, ascending index), or the whole map
    /// (full) while no table is known (or the table is empty and no tile has
    /// given the grid's geometry yet). false (and
    /// *out unchanged) when there is nothing to ask: exact, or only waiting
    /// for the status of a publication whose tiles arrived.
    bool repair_request(int64_t utime, coverage_resync_t *out,
                        const std::string &requester = "covplan",
                        size_t max_tiles = kMaxRequestTiles);
    bool table_known() const { return table_known_; }
    int64_t epoch() const { return epoch_; }
    int64_t table_publication() const { return table_pub_; }
    /// Tiles of the latest table not held at their listed version.
    int64_t missing_tiles() const { return missing_n_; }

    /// !exact(): the mirror lacks tiles, or no table is known yet.
    bool needs_resync() const { return !exact(); }
    /// Why the latest refused tile or table was refused (empty: none yet).
    const std::string &last_error() const { return last_error_; }

    const cov_grid_t *grid() const { return grid_.get(); }
    int64_t next_seq() const { return next_seq_; } ///< seq after the latest tile (-1: none)

    // ---- counters (since construction)
    int64_t gaps() const {
        return gaps_;
    } ///< loss events: seq jumps, lost last tiles (seen at a status)
    int64_t applied() const { return applied_; } ///< tile messages applied
    int64_t invalid() const { return invalid_; } ///< tile messages refused (any reason)
    int64_t format_refused() const {
        return format_refused_;
    } ///< of those, of a format version this build does not read
    int64_t encoding_refused() const {
        return encoding_refused_;
    } ///< of those, of an encoding their format version does not define
    int64_t stale() const { return stale_; } ///< older versions / epochs ignored
    int64_t tiles_missing_detected() const {
        return detected_;
    } ///< (tile, version) found missing, once each
    int64_t tiles_repaired() const { return repaired_; } ///< of those, received afterwards
    int64_t tiles_cleared() const { return cleared_; }   ///< held tiles a table no longer listed
    int64_t requests() const { return requests_; } ///< repair requests made (full ones included)
    int64_t full_requests() const { return full_requests_; }
    int64_t tables_invalid() const { return tables_invalid_; }

  private:
    Result refuse(std::string why);
    bool grid_for(const coverage_tile_t &t);
    bool same_geometry(const coverage_tile_t &t) const;
    bool make_grid(const coverage_tile_t &t);
    void new_epoch(int64_t epoch);
    bool count_loss(const coverage_tile_t &t);
    void count_lost_before(int64_t tile_seq_next);
    bool store(const coverage_tile_t &t, const std::vector<cov_q16_t> &values);
    bool take_table(const coverage_status_t &s);
    void clear_unlisted();
    void clear_tile(int32_t tx, int32_t ty);
    void cool(int64_t utime);
    cov_status_t put_tile(int32_t tx, int32_t ty, const std::vector<cov_q16_t> &v);
    size_t index(int32_t tx, int32_t ty) const {
        return static_cast<size_t>(ty) * static_cast<size_t>(tiles_x_) + static_cast<size_t>(tx);
    }

    GridPtr grid_;
    int32_t tiles_x_ = 0, tiles_y_ = 0;       ///< of grid_
    std::vector<cov_q16_t> decoded_;          ///< the latest tile's values (reused per tile)
    std::vector<uint8_t> z_scratch_, z_work_; ///< the cold codec's output and work space
    std::string last_error_;
    // loss counting (gaps_ only)
    int64_t next_seq_ = -1;       ///< seq after the latest tile (-1: nothing yet)
    int64_t gap_counted_to_ = -1; ///< seqs below this are accounted for (received or counted lost)
    // per-tile repair
    int64_t epoch_ = -1;
    std::vector<int64_t> held_;    ///< version held per tile (ty * tiles_x + tx; 0: all ones)
    std::vector<int64_t> want_;    ///< the latest table's version per tile (0: not listed)
    std::vector<uint8_t> missing_; ///< held_ < want_
    std::vector<int64_t> counted_; ///< version last counted as missing per tile
    bool table_known_ = false;
    int64_t table_pub_ = -1, table_seq_next_ = -1;
    int32_t table_tx_ = 0, table_ty_ = 0;
    int64_t newest_pub_ = -1; ///< newest publication of a tile received (this epoch)
    int64_t missing_n_ = 0;
    // cold tiles (set_cold)
    const cov_tile_codec_t *cold_codec_ = nullptr;
    int64_t cold_after_us_ = 0, last_cool_utime_ = 0;
    int32_t cold_cache_tiles_ = 0;
    // counters
    int64_t gaps_ = 0, applied_ = 0, invalid_ = 0, format_refused_ = 0, encoding_refused_ = 0;
    int64_t stale_ = 0;
    int64_t detected_ = 0, repaired_ = 0, cleared_ = 0;
    int64_t requests_ = 0, full_requests_ = 0, tables_invalid_ = 0;
};

} // namespace cov

#endif // COV_WIRE_MIRROR_HPP
