// leg_tracker.hpp - leg detection from SONAR, VEHICLE and NAV, by utime.
//
// A LEG is a time interval of one window during which the sonar was on, the
// vehicle was on a track (VEHICLE mode ON_TRACK) and its heading stayed within
// straight_tol_deg of the leg's axis (turns produce no looks); a leg starts
// only below max_turn_rate_deg_s. SONAR and VEHICLE changes are kept by their
// utime and looked up at each NAV's utime, so the legs do not depend on the
// order in which the channels arrive (live over UDP vs a replayed log).
//
// The tracker holds the provisional legs of the windows not folded yet, in
// time order; it applies no looks (MapCore applies the open leg's growth to
// the live map, the window folder the smoothed legs to the base).
#ifndef COV_COVMAP_LEG_TRACKER_HPP
#define COV_COVMAP_LEG_TRACKER_HPP

#include <cstdint>
#include <string>
#include <vector>

#include "map_leg.hpp"

namespace cov {

class LegTracker {
  public:
    /// default_curve: the curve of legs before any SONAR names one
    LegTracker(double straight_tol_deg, double max_turn_rate_deg_s, std::string default_curve);

    /// A SONAR state change at utime (curve ignored when off).
    void on_sonar(int64_t utime, bool on, const std::string &curve);
    /// A VEHICLE mode change at utime.
    void on_vehicle(int64_t utime, int8_t mode);
    /// A NAV pose (utime strictly after the previous one) of window window_id;
    /// windows <= last_folded are closed and get no legs. Returns the open leg
    /// when this pose extended it (its new part is to be applied), else nullptr.
    Leg *on_nav(const cov_pose_sample_t &s, int64_t window_id, int64_t last_folded);
    /// The legs of windows <= window_id (the open one closed first), removed
    /// from the tracker, in time order: the legs a fold of window_id makes final.
    std::vector<Leg> take_through(int64_t window_id);
    /// utime is after the previous NAV's (or there was none)
    bool after_last_nav(int64_t utime) const { return !have_prev_nav_ || utime > prev_nav_.utime; }
    /// Forget every leg (a restored checkpoint: the open windows are unknown).
    void clear_legs() { legs_.clear(); }

    std::vector<Leg> &legs() { return legs_; }
    const std::vector<Leg> &legs() const { return legs_; }

  private:
    struct SonarState {
        int64_t utime;
        bool on;
        std::string curve;
    };
    struct ModeState {
        int64_t utime;
        int8_t mode;
    };
    const SonarState *sonar_at(int64_t utime) const;
    int8_t mode_at(int64_t utime) const;
    void prune_history(int64_t utime);
    void close_leg();
    void start_leg(const cov_pose_sample_t &s, int64_t window_id, const std::string &curve);

    double straight_tol_rad_;
    double max_turn_rate_rad_s_;
    std::string default_curve_;
    std::string curve_; ///< curve of the latest SONAR that was on
    std::vector<SonarState> sonar_hist_;
    std::vector<ModeState> mode_hist_;
    bool have_prev_nav_ = false;
    cov_pose_sample_t prev_nav_{};
    std::vector<Leg> legs_;
};

} // namespace cov

#endif // COV_COVMAP_LEG_TRACKER_HPP
