#include "cov/common/lcm_convert.hpp"

namespace cov {

dvl_t to_lcm(const DvlSample& s)
{
  dvl_t m;
  m.utime = s.utime;
  m.forward_mps = s.forward_mps;
  m.starboard_mps = s.starboard_mps;
  m.down_mps = s.down_mps;
  m.valid = s.valid;
  m.fom_mps = s.fom_mps;
  m.altitude_m = s.altitude_m;
  return m;
}

heading_t to_lcm(const HeadingSample& s)
{
  heading_t m;
  m.utime = s.utime;
  m.heading_rad = s.heading_rad;
  m.std_rad = s.std_rad;
  return m;
}

gps_t to_lcm(const GpsSample& s)
{
  gps_t m;
  m.utime = s.utime;
  m.lat_deg = s.lat_deg;
  m.lon_deg = s.lon_deg;
  m.alt_m = s.alt_m;
  m.h_std_m = s.h_std_m;
  m.fix_quality = s.fix_quality;
  m.num_sats = s.num_sats;
  return m;
}

vehicle_t to_lcm(const VehicleSample& s)
{
  vehicle_t m;
  m.utime = s.utime;
  m.event = static_cast<int8_t>(s.event);
  m.mode = static_cast<int8_t>(s.mode);
  m.track_id = s.track_id;
  m.depth_m = s.depth_m;
  m.speed_mps = s.speed_mps;
  return m;
}

track_t to_lcm(const TrackCommand& s)
{
  track_t m;
  m.utime = s.utime;
  m.track_id = s.track_id;
  m.start_x_m = s.start_x_m;
  m.start_y_m = s.start_y_m;
  m.end_x_m = s.end_x_m;
  m.end_y_m = s.end_y_m;
  m.speed_mps = s.speed_mps;
  m.reason = s.reason;
  return m;
}

truth_t to_lcm(const TruthSample& s)
{
  truth_t m;
  m.utime = s.utime;
  m.x_m = s.x_m;
  m.y_m = s.y_m;
  m.heading_rad = s.heading_rad;
  m.vel_east_mps = s.vel_east_mps;
  m.vel_north_mps = s.vel_north_mps;
  m.current_east_mps = s.current_east_mps;
  m.current_north_mps = s.current_north_mps;
  m.compass_bias_rad = s.compass_bias_rad;
  m.dvl_scale = s.dvl_scale;
  m.cross_track_m = s.cross_track_m;
  m.track_id = s.track_id;
  return m;
}

DvlSample from_lcm(const dvl_t& m)
{
  DvlSample s;
  s.utime = m.utime;
  s.forward_mps = m.forward_mps;
  s.starboard_mps = m.starboard_mps;
  s.down_mps = m.down_mps;
  s.valid = m.valid;
  s.fom_mps = m.fom_mps;
  s.altitude_m = m.altitude_m;
  return s;
}

HeadingSample from_lcm(const heading_t& m)
{
  HeadingSample s;
  s.utime = m.utime;
  s.heading_rad = m.heading_rad;
  s.std_rad = m.std_rad;
  return s;
}

GpsSample from_lcm(const gps_t& m)
{
  GpsSample s;
  s.utime = m.utime;
  s.lat_deg = m.lat_deg;
  s.lon_deg = m.lon_deg;
  s.alt_m = m.alt_m;
  s.h_std_m = m.h_std_m;
  s.fix_quality = m.fix_quality;
  s.num_sats = m.num_sats;
  return s;
}

VehicleSample from_lcm(const vehicle_t& m)
{
  VehicleSample s;
  s.utime = m.utime;
  s.event = static_cast<VehicleEvent>(m.event);
  s.mode = static_cast<VehicleMode>(m.mode);
  s.track_id = m.track_id;
  s.depth_m = m.depth_m;
  s.speed_mps = m.speed_mps;
  return s;
}

TrackCommand from_lcm(const track_t& m)
{
  TrackCommand s;
  s.utime = m.utime;
  s.track_id = m.track_id;
  s.start_x_m = m.start_x_m;
  s.start_y_m = m.start_y_m;
  s.end_x_m = m.end_x_m;
  s.end_y_m = m.end_y_m;
  s.speed_mps = m.speed_mps;
  s.reason = m.reason;
  return s;
}

}  // namespace cov
