// lcm_convert.hpp - samples <-> generated LCM C++ messages (package cov).
// from_lcm() copies fields verbatim; validation is the core's job.
#ifndef COV_WIRE_LCM_CONVERT_HPP
#define COV_WIRE_LCM_CONVERT_HPP

#include <cov/depth_t.hpp>
#include <cov/dvl_t.hpp>
#include <cov/gps_t.hpp>
#include <cov/heading_t.hpp>
#include <cov/mission_t.hpp>
#include <cov/nav_sample_t.hpp>
#include <cov/track_t.hpp>
#include <cov/truth_t.hpp>
#include <cov/vehicle_t.hpp>

#include "cov/common/samples.hpp"

namespace cov {

class nav_t;
class nav_trajectory_t;
class coverage_tile_t;
class coverage_status_t;
class coverage_resync_t;

depth_t to_lcm(const DepthSample &s);
dvl_t to_lcm(const DvlSample &s);
heading_t to_lcm(const HeadingSample &s);
gps_t to_lcm(const GpsSample &s);
vehicle_t to_lcm(const VehicleSample &s);
track_t to_lcm(const TrackCommand &s);
truth_t to_lcm(const TruthSample &s);

DepthSample from_lcm(const depth_t &m);
DvlSample from_lcm(const dvl_t &m);
HeadingSample from_lcm(const heading_t &m);
GpsSample from_lcm(const gps_t &m);
VehicleSample from_lcm(const vehicle_t &m);
TrackCommand from_lcm(const track_t &m);
mission_t to_lcm(const MissionSample &s);

/** One smoothed pose of NAV_TRAJECTORY as libcov's pass sample: the position
 *  covariance's off-diagonal is the mean of pos_cov[1] and pos_cov[2] (the
 *  message carries both halves of the symmetric matrix). Heading copied
 *  verbatim. Cannot fail. */
cov_pose_sample_t to_pose_sample(const nav_sample_t &p);
/** The same for the filtered pose of a NAV message. Cannot fail. */
cov_pose_sample_t to_pose_sample(const nav_t &m);
/** A NAV_TRAJECTORY as a TrajectoryWindow (every sample through to_pose_sample). */
TrajectoryWindow from_lcm(const nav_trajectory_t &m);
/** The fields of COVERAGE_STATUS the planner's sequencing reads. */
CoverageStatusSample from_lcm(const coverage_status_t &m);

/**
 * Array-length pre-check of an encoded message (fingerprint included): false
 * when a variable-length array claims more elements than the bytes left in the
 * buffer could hold. lcm-gen 1.3.1's C++ decode() resizes the std::vector to
 * the length field BEFORE it checks the buffer, so one 100-byte garbage NAV
 * claiming n_cov = 3e8 would allocate and zero-fill 2.4 GB and only then fail
 * (found by test/fuzz, regress/lcm_handlers/nav-huge-array-length.bin). The
 * check refuses exactly the buffers decode() would refuse after allocating.
 * One overload per type with arrays; offsets are asserted against the
 * generated encoders by test/covmap/test_lcm_precheck.cpp.
 */
bool lcm_arrays_fit(const nav_t *, const void *data, uint32_t size);
bool lcm_arrays_fit(const nav_trajectory_t *, const void *data, uint32_t size);
bool lcm_arrays_fit(const coverage_tile_t *, const void *data, uint32_t size);
bool lcm_arrays_fit(const coverage_status_t *, const void *data, uint32_t size);
bool lcm_arrays_fit(const coverage_resync_t *, const void *data, uint32_t size);
/** Types without variable-length arrays of their own (string lengths are checked
 *  by the generated decode, hardened by cmake/LcmGenHarden.cmake). */
inline bool lcm_arrays_fit(const void *, const void *, uint32_t) {
    return true;
}

/**
 * Decode an LCM buffer into a generated C++ message. Returns false on a short
 * or malformed buffer (generated decode returns < 0, or throws
 * std::length_error on a negative array length in LCM 1.3.1) and on array
 * lengths the buffer cannot hold (lcm_arrays_fit, before any allocation).
 */
template <typename Msg> bool decode_lcm(const void *data, uint32_t size, Msg *out) {
    if (!lcm_arrays_fit(static_cast<const Msg *>(out), data, size))
        return false;
    try {
        return out->decode(data, 0, static_cast<int>(size)) >= 0;
    } catch (const std::exception &) {
        return false;
    }
}

} // namespace cov

#endif // COV_WIRE_LCM_CONVERT_HPP
