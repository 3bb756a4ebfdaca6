// map_leg.hpp - a leg (one straight sonar pass of one window) and the look
// models that turn its poses into looks; shared by the leg tracker (live
// looks), the window folder (final looks) and MapCore (the live rebuild).
#ifndef COV_COVMAP_MAP_LEG_HPP
#define COV_COVMAP_MAP_LEG_HPP

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "libcov/cov.h"
#include "libcov/handles.hpp"

namespace cov {

struct Leg {
    int64_t window_id = 0;
    std::string curve;
    std::vector<cov_pose_sample_t> samples; ///< filtered or smoothed poses
    cov_pass_axis_t axis{};
    double axis_heading_rad = 0;
    double a_done_m = 0; ///< applied up to (exclusive)
    bool open = true;
    bool live_pending =
        false; ///< grown since its growth was last applied to live (MapCore::sync_live)
    // Incremental application (apply_leg, all == false) of an open leg:
    // the "records", samples whose along-track coordinate exceeds every
    // earlier sample's (the samples cov_pass_traverse keeps), found once
    // each, so that a NAV costs O(new samples), not O(leg).
    std::vector<size_t> recs; ///< indices of the records, in order
    size_t rec_scanned = 0;   ///< samples [0, rec_scanned) examined
    size_t rec_from = 0;      ///< recs[rec_from]: the last record at or before a_done_m
    double rec_max_m = 0;     ///< along-track coordinate of the last record
};

/// The curves a core may use by name and their look models (made on first
/// use), all at the core's histogram levels.
class LookModels {
  public:
    explicit LookModels(const cov_levels_t &levels) : levels_(levels) {}
    bool has(const std::string &curve) const { return curves_.count(curve) != 0; }
    /// Takes ownership; replaces a curve of the same name.
    void add(const std::string &name, CurvePtr curve) { curves_[name] = std::move(curve); }
    const std::map<std::string, CurvePtr> &curves() const { return curves_; }
    void set_levels(const cov_levels_t &levels) { levels_ = levels; }
    const cov_levels_t &levels() const { return levels_; }
    /// nullptr for an unknown curve (or when its model cannot be built)
    const cov_lookmodel_t *get(const std::string &curve);

  private:
    cov_levels_t levels_;
    std::map<std::string, CurvePtr> curves_;
    std::map<std::string, LookModelPtr> models_;
};

/// Apply a leg's looks to g: all == true, the part before a_done_m at once;
/// all == false, the new part of an open leg since the last call (bit for bit
/// what applying the whole leg gives when suffix_exact). A leg of fewer than
/// two poses, or of a curve without a model, looks at nothing (COV_OK).
cov_status_t apply_leg(cov_grid_t *g, LookModels &models, Leg &leg, bool all, bool suffix_exact);

} // namespace cov

#endif // COV_COVMAP_MAP_LEG_HPP
