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
    require(c.max_scan_rows >= 0, "max_scan_rows", std::to_string(c.max_scan_rows), ">= 0");
    require(std::isfinite(c.survey_heading_rad), "survey_heading_rad", num(c.survey_heading_rad),
            "finite");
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

/// The outer ring and the keep-out holes: the stop rule, (33) and B(d) count
/// only the cells inside the ring and outside every hole.
WorkspacePtr make_workspace(const PlanConfig &c) {
    const std::vector<double> &xy = c.workspace_xy_m;
    cov_workspace_t *w = nullptr;
    require(xy.size() >= 6 && xy.size() % 2 == 0 &&
                cov_workspace_create(xy.data(), xy.size() / 2, &w) == COV_OK,
            "workspace", std::to_string(xy.size()) + " coordinates",
            "a valid polygon of >= 3 (x, y) vertices (m)");
    WorkspacePtr ws(w);
    for (size_t i = 0; i < c.holes_xy_m.size(); i++) {
        const std::vector<double> &h = c.holes_xy_m[i];
        require(h.size() >= 6 && h.size() % 2 == 0 &&
                    cov_workspace_check_hole(w, h.data(), h.size() / 2, nullptr) == COV_OK &&
                    cov_workspace_add_hole(w, h.data(), h.size() / 2) == COV_OK,
                "holes",
                "hole " + std::to_string(i) + " of " + std::to_string(h.size()) + " coordinates",
                "a keep-out ring of >= 3 (x, y) vertices inside the workspace");
    }
    return ws;
}

} // namespace

PlanCore::PlanCore(const PlanConfig &cfg)
    : cfg_(checked(cfg)), curve_(load_curve(cfg_.curve)), ws_(make_workspace(cfg_)),
      legs_(LegGeometry::of_workspace(ws_.get(), survey_axis_rad(cfg_.survey_heading_rad),
                                      cfg_.run_in_m)),
      clip_(legs_, ws_.get(), cov_curve_reach_m(curve_.get())),
      scorer_(cfg_, curve_.get(), ws_.get(), legs_),
      lawn_spacing_m_(ideal_lawnmower_spacing_m(curve_.get(), cfg_.objective)),
      behind_m_(no_gap_behind_m(curve_.get(), cfg_.objective.w_avg, cfg_.sigma0_m)) {
    if (lawn_spacing_m_ <= 0)
        throw ConfigError("[plan] curve = '" + cfg_.curve + "': cannot reach w_avg = " +
                          num(cfg_.objective.w_avg) + " even with touching tracks");
    planner_ = make_planner(cfg_.planner, PlanContext{cfg_, curve_.get(), legs_, clip_, scorer_,
                                                      lawn_spacing_m_, behind_m_});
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
    std::vector<cov_pose_sample_t> survey = smoothed; // the drift model's frame
    for (cov_pose_sample_t &p : survey)
        legs_.from_local(p.x_m, p.y_m, &p.x_m, &p.y_m);
    scorer_.observe(survey, last_offset_, last_north_, last_span_);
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

void PlanCore::refresh(const cov_grid_t *map) {
    if (!map || !scorer_.prepare(map)) // the region is rasterised here, not in a decision
        return;
    cov_criteria_t c{};
    double confident = 0;
    (void)cov_criteria_cache_eval(criteria_.get(), map, scorer_.region(), &cfg_.objective,
                                  1.0 - cfg_.confidence, &c, &confident);
}

size_t PlanCore::criteria_tiles_recomputed() const {
    return cov_criteria_cache_recomputed(criteria_.get());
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
    const PlannedLeg local = legs_.leg_to_local(leg);
    d->offset_m = leg.offset_m;
    d->start_x_m = local.start_x_m;
    d->start_y_m = local.start_y_m;
    d->end_x_m = local.end_x_m;
    d->end_y_m = local.end_y_m;
    d->track_index = tracks_;
    tracks_++;
    last_offset_ = leg.offset_m;
    have_last_ = true;
    last_north_ = leg.north;
    last_span_ =
        LegSpan{std::min(leg.start_y_m, leg.end_y_m), std::max(leg.start_y_m, leg.end_y_m)};
}

bool PlanCore::next_piece(PlanDecision *d) {
    // the rest of a line the workspace cut: flown before anything new is chosen,
    // unless the adaptive stop rule already holds (the baselines fly their list)
    const bool stop = d->objective_met && cfg_.planner == PlannerKind::kAdaptive;
    if (pending_.empty() || stop || tracks_ >= cfg_.max_tracks) {
        pending_.clear();
        return false;
    }
    const LegSpan piece = pending_.front();
    pending_.erase(pending_.begin());
    hand_out(d, LegGeometry::leg_on(pending_offset_, piece, last_north_));
    char buf[96];
    std::snprintf(buf, sizeof buf, "the next piece of the line at d=%.1f m (y %.1f..%.1f m)",
                  pending_offset_, piece.y0_m, piece.y1_m);
    d->reason = buf;
    return true;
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
    if (next_piece(&d))
        return d;
    PlanInput in;
    in.map = map;
    legs_.from_local(vx, vy, &in.vehicle_x_m, &in.vehicle_y_m);
    in.objective_met = d.objective_met;
    in.tracks_planned = choices_;
    in.vehicle_heading_rad = have_last_ ? (last_north_ ? 0.0 : M_PI) : NAN;
    const PlanChoice c = planner_->decide(in);
    d.candidates = c.candidates;
    d.reason = c.reason;
    d.done = c.done;
    if (c.done)
        return d;
    choices_++;
    const LegSpan span = c.has_span ? c.span : clip_.line_span(c.offset_m);
    const PlannedLeg line = LegGeometry::leg_on(
        c.offset_m, span, c.has_span ? c.north : LegGeometry::heads_north(span, in.vehicle_y_m));
    std::vector<LegSpan> pieces = clip_.pieces(line.offset_m, span);
    if (!line.north)
        std::reverse(pieces.begin(), pieces.end()); // flown in the order of travel
    pending_.assign(pieces.begin() + 1, pieces.end());
    pending_offset_ = line.offset_m;
    hand_out(&d, LegGeometry::leg_on(line.offset_m, pieces.front(), line.north));
    if (pieces.size() > 1)
        d.reason += ", piece 1 of " + std::to_string(pieces.size()) + " (the workspace cuts it)";
    d.benefit_bits = c.benefit_bits;
    d.predicted_area_mean = c.predicted_area_mean;
    return d;
}

} // namespace cov
