// map_counters.hpp - MapCore's counters (reported in COVERAGE_STATUS).
#ifndef COV_COVMAP_MAP_COUNTERS_HPP
#define COV_COVMAP_MAP_COUNTERS_HPP

#include <cstdint>

#include "cov/coverage_status_t.hpp"

namespace cov {

struct MapCounters {
    int64_t nav_accepted = 0, nav_rejected = 0;
    int64_t trajectory_accepted = 0, trajectory_rejected = 0;
    int64_t sonar_accepted = 0, sonar_rejected = 0;
    int64_t vehicle_accepted = 0, vehicle_rejected = 0;
    int64_t checkpoints_written = 0, checkpoint_failures = 0;
    int64_t resync_requests = 0; ///< on_resync() calls
    int64_t resync_full = 0;     ///< of those, answered with the whole map
    int64_t tiles_requested = 0; ///< tiles named by per-tile requests (valid, distinct)
    int64_t tiles_resent = 0;    ///< unchanged tiles re-sent because a request named them
    int64_t tiles_unchanged = 0; ///< written tiles not sent: their bytes equal the published ones
    int64_t redo_deferred = 0;   ///< re-published windows held for the next publication
    int64_t trajectory_void = 0; ///< accepted windows without samples (a reset): looks dropped
};

/// The counters COVERAGE_STATUS carries.
inline void put_counters(const MapCounters &c, coverage_status_t *s) {
    s->nav_accepted = c.nav_accepted;
    s->nav_rejected = c.nav_rejected;
    s->trajectory_accepted = c.trajectory_accepted;
    s->trajectory_rejected = c.trajectory_rejected;
    s->sonar_accepted = c.sonar_accepted;
    s->sonar_rejected = c.sonar_rejected;
    s->vehicle_accepted = c.vehicle_accepted;
    s->vehicle_rejected = c.vehicle_rejected;
    s->checkpoints_written = c.checkpoints_written;
    s->checkpoint_failures = c.checkpoint_failures;
}

} // namespace cov

#endif // COV_COVMAP_MAP_COUNTERS_HPP
