// lcm_convert.hpp - samples <-> generated LCM C++ messages (package cov).
// from_lcm() copies fields verbatim; validation is the core's job.
#ifndef COV_COMMON_LCM_CONVERT_HPP
#define COV_COMMON_LCM_CONVERT_HPP

#include <cov/dvl_t.hpp>
#include <cov/gps_t.hpp>
#include <cov/heading_t.hpp>
#include <cov/track_t.hpp>
#include <cov/truth_t.hpp>
#include <cov/vehicle_t.hpp>

#include "cov/common/samples.hpp"

namespace cov {

dvl_t to_lcm(const DvlSample& s);
heading_t to_lcm(const HeadingSample& s);
gps_t to_lcm(const GpsSample& s);
vehicle_t to_lcm(const VehicleSample& s);
track_t to_lcm(const TrackCommand& s);
truth_t to_lcm(const TruthSample& s);

DvlSample from_lcm(const dvl_t& m);
HeadingSample from_lcm(const heading_t& m);
GpsSample from_lcm(const gps_t& m);
VehicleSample from_lcm(const vehicle_t& m);
TrackCommand from_lcm(const track_t& m);

/**
 * Decode an LCM buffer into a generated C++ message. Returns false on a short
 * or malformed buffer (generated decode returns < 0, or throws
 * std::length_error on a negative array length in LCM 1.3.1).
 */
template <typename Msg>
bool decode_lcm(const void* data, uint32_t size, Msg* out)
{
  try {
    return out->decode(data, 0, static_cast<int>(size)) >= 0;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace cov

#endif  // COV_COMMON_LCM_CONVERT_HPP
