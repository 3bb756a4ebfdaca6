// plan_core.cpp - see plan_core.hpp.
#include "plan_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>

#include "cov/common/core_status.hpp"
#include "planner_adaptive.hpp"
#include "planner_lawnmower.hpp"
#include "planner_overlap.hpp"

namespace cov {

namespace {

std::string num(double v) { // a value as the config file would write it
    char buf[48];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

void require(bool ok, const char *key, const std::string &value, const char *allowed) {
    if (!ok)
        throw ConfigError(std::string("[plan] ") + key + " = " + value + ": must be " + allowed);
}

const PlanConfig &checked(const PlanConfig &c) {
    require(cov_objective_check(&c.objective) == COV_OK, "objective",
            "{w_thresh " + num(c.objective.w_thresh) + ", w_avg " + num(c.objective.w_avg) +
                ", p1 " + num(c.objective.p1) + ", p2 " + num(c.objective.p2) + "}",
            "w_thresh in (0.5, 1], p1, p2 in [0, 1], w_avg in [0.5, 1]");
    require(c.confidence > 0 && c.confidence < 1, "confidence", num(c.confidence), "in (0, 1)");
    require(c.sigma0_m >= 0, "sigma0_m", num(c.sigma0_m) + " m", ">= 0");
    require(c.sigma_growth >= 0, "sigma_growth", num(c.sigma_growth) + " m/m", ">= 0");
    require(c.candidate_step_m > 0, "candidate_step_m", num(c.candidate_step_m) + " m", "> 0");
    require(c.max_tracks >= 1, "max_tracks", std::to_string(c.max_tracks), ">= 1");
    require(c.eval_row_step >= 1, "eval_row_step", std::to_string(c.eval_row_step), ">= 1");
    require(c.turn_radius_m >= 0 && std::isfinite(c.turn_radius_m), "turn_radius_m",
            num(c.turn_radius_m) + " m", "finite and >= 0");
    return c;
}

CurvePtr load_curve(const std::string &name) {
    cov_curve_t *c = nullptr;
    if (cov_curve_preset(name.c_str(), &c) == COV_OK)
        return CurvePtr(c);
    cov_parse_error_t pe{};
    if (cov_curve_load_csv(name.c_str(), &c, &pe) == COV_OK)
        return CurvePtr(c);
    throw ConfigError("[plan] curve = '" + name + "': neither a preset nor a readable CSV");
}

WorkspacePtr make_workspace(const std::vector<double> &xy) {
    cov_workspace_t *ws = nullptr;
    require(xy.size() >= 6 && xy.size() % 2 == 0 &&
                cov_workspace_create(xy.data(), xy.size() / 2, &ws) == COV_OK,
            "workspace", std::to_string(xy.size()) + " coordinates",
            "a valid polygon of >= 3 (x, y) vertices (m)");
    return WorkspacePtr(ws);
}

LegGeometry legs_of(const cov_workspace_t *ws, double run_in_m) {
    double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
    cov_workspace_bounds(ws, &xmin, &ymin, &xmax, &ymax);
    return LegGeometry(xmin, ymin, xmax, ymax, run_in_m);
}

} // namespace

PlanCore::PlanCore(const PlanConfig &cfg)
    : cfg_(checked(cfg)), curve_(load_curve(cfg_.curve)), ws_(make_workspace(cfg_.workspace_xy_m)),
      legs_(legs_of(ws_.get(), cfg_.run_in_m)), scorer_(cfg_, curve_.get(), ws_.get(), legs_),
      lawn_spacing_m_(ideal_lawnmower_spacing_m(curve_.get(), cfg_.objective)),
      behind_m_(no_gap_behind_m(curve_.get(), cfg_.objective.w_avg, cfg_.sigma0_m)) {
    if (lawn_spacing_m_ <= 0)
        throw ConfigError("[plan] curve = '" + cfg_.curve + "': cannot reach w_avg = " +
                          num(cfg_.objective.w_avg) + " even with touching tracks");
    planner_ = make_planner(
        cfg_.planner, PlanContext{cfg_, curve_.get(), legs_, scorer_, lawn_spacing_m_, behind_m_});
    cov_criteria_cache_t *cc = nullptr;
    if (cov_criteria_cache_create(&cc) != COV_OK)
        throw std::bad_alloc();
    criteria_.reset(cc);
}

PlanCore::~PlanCore() = default;

std::unique_ptr<PlanCore> PlanCore::create(const PlanConfig &cfg) {
    return std::make_unique<PlanCore>(cfg);
}

double PlanCore::overlap_spacing_m() const {
    return cov::overlap_spacing_m(lawn_spacing_m_, cfg_.overlap_drift_m);
}

double PlanCore::drift_offset_m(bool north, int band) const {
    return scorer_.drift().offset_m(north, band);
}

double PlanCore::drift_sigma_m(bool north, int band) const {
    return scorer_.drift().sigma_m(north, band);
}

void PlanCore::observe_trajectory(const std::vector<cov_pose_sample_t> &smoothed) {
    if (!have_last_ || smoothed.empty())
        return;
    scorer_.observe(smoothed, last_offset_, last_north_, last_span_);
}

bool PlanCore::evaluate(const cov_grid_t *map, double d_m, bool north, double *benefit,
                        double *area_mean, double *area_cells) {
    if (!scorer_.prepare(map))
        return false;
    scorer_.begin_decision(map); // the caller may have changed the map since the last call
    PassScore s;
    if (!planner_->score(map, d_m, north, &s))
        return false;
    if (benefit)
        *benefit = s.benefit_bits;
    if (area_mean)
        *area_mean = s.area_mean;
    if (area_cells)
        *area_cells = s.area_cells;
    return true;
}

void PlanCore::judge(const cov_grid_t *map, PlanDecision *d) {
    // as cov_criteria_eval and cov_criteria_confident_mean, at the cost of the changed tiles
    if (cov_criteria_cache_eval(criteria_.get(), map, scorer_.region(), &cfg_.objective,
                                1.0 - cfg_.confidence, &d->criteria,
                                &d->confident_mean) != COV_OK) {
        cov_criteria_eval(map, scorer_.region(), &cfg_.objective, &d->criteria); // out of memory
        cov_criteria_confident_mean(map, scorer_.region(), 1.0 - cfg_.confidence,
                                    &d->confident_mean);
    }
    d->objective_met = cfg_.stop_rule == StopRule::kExpectation
                           ? d->criteria.met17 != 0
                           : d->confident_mean > cfg_.objective.w_avg;
}

void PlanCore::hand_out(PlanDecision *d, const PlannedLeg &leg) {
    d->offset_m = leg.offset_m;
    d->start_x_m = leg.start_x_m;
    d->start_y_m = leg.start_y_m;
    d->end_x_m = leg.end_x_m;
    d->end_y_m = leg.end_y_m;
    d->track_index = tracks_;
    tracks_++;
    last_offset_ = leg.offset_m;
    have_last_ = true;
    last_north_ = leg.north;
    last_span_ =
        LegSpan{std::min(leg.start_y_m, leg.end_y_m), std::max(leg.start_y_m, leg.end_y_m)};
}

PlanDecision PlanCore::decide(const cov_grid_t *map, double vx, double vy) {
    PlanDecision d;
    if (!map || !scorer_.prepare(map)) {
        d.done = true;
        d.reason = "no usable map";
        return d;
    }
    scorer_.begin_decision(map); // the map changed since the last decision
    judge(map, &d);
    PlanInput in;
    in.map = map;
    in.vehicle_x_m = vx;
    in.vehicle_y_m = vy;
    in.objective_met = d.objective_met;
    in.tracks_planned = tracks_;
    in.vehicle_heading_rad = have_last_ ? (last_north_ ? 0.0 : M_PI) : NAN;
    const PlanChoice c = planner_->decide(in);
    d.candidates = c.candidates;
    d.reason = c.reason;
    d.done = c.done;
    if (c.done)
        return d;
    hand_out(&d, c.has_span ? LegGeometry::leg_on(c.offset_m, c.span, c.north)
                            : legs_.leg_at(c.offset_m, vy));
    d.benefit_bits = c.benefit_bits;
    d.predicted_area_mean = c.predicted_area_mean;
    return d;
}

} // namespace cov
