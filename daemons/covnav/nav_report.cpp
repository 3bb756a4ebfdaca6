#include "covnav/nav_report.hpp"

#include "cov/common/json_number.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace cov::nav {

namespace {

bool in_band(double v) {
    return v >= kChi2Dof2Lo && v <= kChi2Dof2Hi;
}

} // namespace

void NavReport::add_fix(const GpsSample &g, const GpsResult &r) {
    FixRecord f;
    f.utime = g.utime;
    f.lat_deg = g.lat_deg;
    f.lon_deg = g.lon_deg;
    f.x_m = r.fix_x_m;
    f.y_m = r.fix_y_m;
    f.outcome = r.outcome;
    f.reason = r.reason;
    f.nis = r.nis;
    f.test_ratio = r.test_ratio;
    f.innov_e_m = r.innov_e_m;
    f.innov_n_m = r.innov_n_m;
    for (int i = 0; i < 4; i++)
        f.pred_cov[i] = r.pred_cov[i];
    f.r_m2 = r.r_m2;
    f.surfacing = r.surfacing && r.outcome == FixOutcome::kAccepted;
    f.inflation = r.inflation;
    fixes_.push_back(f);
}

NavReportTotals NavReport::totals() const {
    NavReportTotals t;
    double nis_sum = 0.0, nees_sum = 0.0;
    for (const auto &f : fixes_) {
        t.fixes++;
        t.accepted += f.outcome == FixOutcome::kAccepted;
        t.gated += f.outcome == FixOutcome::kGated;
        t.resets += f.outcome == FixOutcome::kReset;
        t.refused += f.outcome == FixOutcome::kRefused;
        t.pending += f.outcome == FixOutcome::kPending;
        if (f.surfacing) {
            t.surfacings++;
            t.surfacings_in_band += in_band(f.nis);
            nis_sum += f.nis;
        }
        t.final_inflation = f.inflation;
    }
    for (const auto &kv : windows_) {
        t.windows++;
        t.windows_in_band += in_band(kv.second.mid);
        nees_sum += kv.second.mid;
    }
    t.mean_surfacing_nis = t.surfacings > 0 ? nis_sum / static_cast<double>(t.surfacings) : 0.0;
    t.mean_window_nees = t.windows > 0 ? nees_sum / static_cast<double>(t.windows) : 0.0;
    return t;
}

std::string totals_json(const NavReportTotals &t) {
    std::string o = "{";
    o += "\"fixes\": " + std::to_string(t.fixes);
    o += ", \"accepted\": " + std::to_string(t.accepted);
    o += ", \"gated\": " + std::to_string(t.gated);
    o += ", \"resets\": " + std::to_string(t.resets);
    o += ", \"refused_while_dived\": " + std::to_string(t.refused);
    o += ", \"pending_init\": " + std::to_string(t.pending);
    o += ", \"surfacings\": " + std::to_string(t.surfacings);
    o += ", \"surfacings_in_band\": " + std::to_string(t.surfacings_in_band);
    o += ", \"mean_surfacing_nis\": " + json_number(t.mean_surfacing_nis);
    o += ", \"windows\": " + std::to_string(t.windows);
    o += ", \"windows_in_band\": " + std::to_string(t.windows_in_band);
    o += ", \"mean_window_nees\": " + json_number(t.mean_window_nees);
    o += ", \"final_inflation\": " + json_number(t.final_inflation);
    o +=
        ", \"band_2dof_95\": [" + json_number(kChi2Dof2Lo) + ", " + json_number(kChi2Dof2Hi) + "]}";
    return o;
}

std::string NavReport::json() const {
    std::string o = "{\n  \"totals\": " + totals_json(totals()) + ",\n  \"fixes\": [\n";
    for (size_t i = 0; i < fixes_.size(); i++) {
        const FixRecord &f = fixes_[i];
        char b[160];
        std::snprintf(b, sizeof b, "    {\"utime\": %" PRId64, f.utime);
        o += b;
        o +=
            ", \"lat_deg\": " + json_number(f.lat_deg) + ", \"lon_deg\": " + json_number(f.lon_deg);
        o += ", \"x_m\": " + json_number(f.x_m) + ", \"y_m\": " + json_number(f.y_m);
        o += std::string(", \"outcome\": \"") + fix_outcome_str(f.outcome) + "\"";
        o += std::string(", \"reason\": \"") + reject_str(f.reason) + "\"";
        o += ", \"surfacing\": " + std::string(f.surfacing ? "true" : "false");
        o += ", \"nis\": " + json_number(f.nis) + ", \"test_ratio\": " + json_number(f.test_ratio);
        o += ", \"innovation_m\": [" + json_number(f.innov_e_m) + ", " + json_number(f.innov_n_m) +
             "]";
        o += ", \"predicted_cov_m2\": [" + json_number(f.pred_cov[0]) + ", " +
             json_number(f.pred_cov[1]) + ", " + json_number(f.pred_cov[2]) + ", " +
             json_number(f.pred_cov[3]) + "]";
        o += ", \"fix_var_m2\": " + json_number(f.r_m2) +
             ", \"inflation\": " + json_number(f.inflation) + "}";
        o += i + 1 < fixes_.size() ? ",\n" : "\n";
    }
    o += "  ],\n  \"windows\": [\n";
    size_t i = 0;
    for (const auto &kv : windows_) {
        const WindowNees &w = kv.second;
        char b[200];
        std::snprintf(b, sizeof b,
                      "    {\"window_id\": %" PRId64 ", \"start_utime\": %" PRId64
                      ", \"end_utime\": %" PRId64 ", \"samples\": %d",
                      w.window_id, w.start_utime, w.end_utime, w.samples);
        o += b;
        o += ", \"nees_mid\": " + json_number(w.mid) + ", \"nees_mean\": " + json_number(w.mean) +
             "}";
        o += ++i < windows_.size() ? ",\n" : "\n";
    }
    o += "  ]\n}\n";
    return o;
}

} // namespace cov::nav
