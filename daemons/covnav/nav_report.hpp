// nav_report.hpp - the calibration record of one run: every GPS fix that
// reached the filter with its innovation, its predicted covariance, its NIS and
// what became of it, plus (where truth exists, in simulation) the NEES of the
// smoothed windows. Pure: it collects and formats; the caller writes the file.
#ifndef COV_NAV_NAV_REPORT_HPP
#define COV_NAV_NAV_REPORT_HPP

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "covnav/nav_core.hpp"

namespace cov::nav {

struct FixRecord {
    int64_t utime = 0;                   ///< us
    double lat_deg = 0.0, lon_deg = 0.0; ///< as received
    double x_m = 0.0, y_m = 0.0;         ///< in the local frame, m
    FixOutcome outcome = FixOutcome::kRefused;
    Reject reason = Reject::kNone;
    double nis = -1.0, test_ratio = -1.0;    ///< -1: not tested
    double innov_e_m = 0.0, innov_n_m = 0.0; ///< m
    double pred_cov[4] = {0, 0, 0, 0};       ///< predicted position covariance before the fix, m^2
    double r_m2 = 0.0;                       ///< fix variance per axis, m^2
    bool surfacing = false;                  ///< the first fix after a dive
    double inflation = 1.0;                  ///< factor after the fix
};

/** NEES (2 dof) of one smoothed window's last publication against the truth. */
struct WindowNees {
    int64_t window_id = 0;
    int64_t start_utime = 0, end_utime = 0;
    double mid = 0.0;  ///< at the sample nearest the window's middle
    double mean = 0.0; ///< over its samples
    int samples = 0;
};

struct NavReportTotals {
    int64_t fixes = 0, accepted = 0, gated = 0, resets = 0, refused = 0, pending = 0;
    int64_t surfacings = 0, surfacings_in_band = 0;
    double mean_surfacing_nis = 0.0; ///< 0 when none
    int64_t windows = 0, windows_in_band = 0;
    double mean_window_nees = 0.0; ///< of the mid-window NEES, 0 when none
    double final_inflation = 1.0;
};

class NavReport {
  public:
    void add_fix(const GpsSample &g, const GpsResult &r);
    /** A window's NEES; a later publication of the same window replaces it. */
    void set_window(const WindowNees &w) { windows_[w.window_id] = w; }
    /** A window re-published void (a reset): the map no longer holds it. */
    void drop_window(int64_t window_id) { windows_.erase(window_id); }
    NavReportTotals totals() const;
    const std::vector<FixRecord> &fixes() const { return fixes_; }
    const std::map<int64_t, WindowNees> &windows() const { return windows_; }
    /** The whole report as JSON (deterministic: same run, same bytes). */
    std::string json() const;

  private:
    std::vector<FixRecord> fixes_;
    std::map<int64_t, WindowNees> windows_;
};

/** JSON of the totals only (for summaries). */
std::string totals_json(const NavReportTotals &t);

} // namespace cov::nav

#endif // COV_NAV_NAV_REPORT_HPP
