// mission_sequencer.cpp - see mission_sequencer.hpp.
#include "mission_sequencer.hpp"

#include <algorithm>

namespace cov {

MissionSequencer::MissionSequencer(const SequencerConfig &cfg, const PlanConfig &plan)
    : cfg_(cfg), planner_(planner_name(plan.planner)), stop_rule_(stop_rule_name(plan.stop_rule)),
      confidence_(plan.confidence) {
    if (!(cfg_.no_window_timeout_us > 0))
        throw ConfigError("[plan] no_window_timeout_s: " +
                          std::to_string(cfg_.no_window_timeout_us * 1e-6) + " s is not positive");
}

Input MissionSequencer::refuse(const char *why) {
    counters_.refused++;
    return Input::refused(why);
}

Input MissionSequencer::on_start(int64_t utime) {
    if (!start_pending_)
        return Input::ok();
    start_ready_ = true;
    start_utime_ = std::max(start_utime_, utime);
    return Input::ok();
}

Input MissionSequencer::on_vehicle(const VehicleSample &v) {
    if (v.utime < vehicle_utime_)
        return refuse("VEHICLE utime went backwards");
    counters_.vehicle++;
    vehicle_utime_ = v.utime;
    if (done_)
        return Input::ok();
    if (v.event == VehicleEvent::kTrackFinished && have_track_ && v.track_id == track_id_) {
        after_track_ = true;
        armed_ = false;
        finished_utime_ = v.utime;
        return Input::ok();
    }
    // every fix refused: decide on the map as it is
    if (after_track_ && v.utime - finished_utime_ > cfg_.no_window_timeout_us) {
        after_track_ = false;
        armed_ = true;
        armed_window_ = -1;
        armed_utime_ = v.utime;
        counters_.timeouts++;
    }
    return Input::ok();
}

Input MissionSequencer::on_trajectory(const TrajectoryWindow &w) {
    if (w.window_end_utime < w.window_start_utime || w.window_id < 0)
        return refuse("NAV_TRAJECTORY window ends before it starts or has a negative id");
    if (w.utime < traj_utime_)
        return refuse("NAV_TRAJECTORY utime went backwards");
    counters_.trajectories++;
    traj_utime_ = w.utime;
    window_ = w.samples;
    if (after_track_ && !done_ && w.window_end_utime >= finished_utime_) {
        after_track_ = false;
        armed_ = true;
        armed_window_ = w.window_id;
        armed_utime_ = w.utime;
    }
    return Input::ok();
}

Input MissionSequencer::on_status(const CoverageStatusSample &s) {
    counters_.statuses++;
    have_status_ = true;
    status_utime_ = std::max(status_utime_, s.utime);
    status_window_ = s.last_window_id;
    return Input::ok();
}

bool MissionSequencer::due(int64_t *utime) const {
    if (!have_status_)
        return false;
    if (start_pending_) {
        *utime = std::max(start_utime_, status_utime_);
        return start_ready_;
    }
    if (!armed_ || (armed_window_ >= 0 && status_window_ < armed_window_))
        return false; // no decision armed, or its window not folded yet
    *utime = std::max(armed_utime_, status_utime_);
    return true;
}

SeqStep MissionSequencer::next(const MirrorState &mirror) const {
    SeqStep s;
    if (done_) {
        s.action = SeqAction::kDone;
        return s;
    }
    if (!due(&s.utime))
        return s;
    if (!mirror.exact) {
        s.action = SeqAction::kRequestTiles;
        s.missing_tiles = mirror.missing_tiles;
        return s;
    }
    s.action = SeqAction::kDecide;
    s.observe_window = finished_utime_ > 0;
    return s;
}

MissionSample MissionSequencer::waiting_report() const {
    MissionSample m;
    m.planner = planner_;
    m.stop_rule = stop_rule_;
    m.confidence = confidence_;
    m.reason = "waiting for the map";
    return m;
}

SeqDecision MissionSequencer::decided(const PlanDecision &d, int64_t utime) {
    SeqDecision out;
    MissionSample &m = out.mission;
    m = waiting_report();
    m.utime = utime;
    m.state = d.done ? MissionState::kDone : MissionState::kTracking;
    m.tracks_done = static_cast<int32_t>(next_track_id_ + (d.done ? 0 : 1));
    m.track_id = d.done ? -1 : next_track_id_;
    m.offset_m = d.offset_m;
    m.benefit_bits = d.benefit_bits;
    m.predicted_area_mean = d.predicted_area_mean;
    m.mean_confidence = d.criteria.mean;
    m.frac16 = d.criteria.frac16;
    m.confident_mean = d.confident_mean;
    m.met16 = d.criteria.met16;
    m.met17 = d.criteria.met17;
    m.done = d.done;
    m.reason = d.reason;
    TrackCommand &t = out.track;
    t.utime = utime;
    t.reason = d.reason;
    if (!d.done) {
        t.track_id = next_track_id_++;
        t.start_x_m = d.start_x_m;
        t.start_y_m = d.start_y_m;
        t.end_x_m = d.end_x_m;
        t.end_y_m = d.end_y_m;
        have_track_ = true;
        track_id_ = t.track_id;
    } else {
        have_track_ = false;
        done_ = true;
    }
    counters_.decisions++;
    start_pending_ = after_track_ = armed_ = false;
    return out;
}

} // namespace cov
