// fuzz_lcm_input.hpp - the input format of fuzz_lcm_handlers (shared with the
// seed generator): a sequence of records
//
//   u8  channel selector (taken modulo kChannelCount, see Channel)
//   u16 payload length L, little-endian (capped by the bytes left)
//   L   payload: an LCM-encoded message (8-byte fingerprint, then fields)
//
// so one input is a stream of mixed messages fed to cores that live for the
// whole input. A short final record takes whatever bytes remain.
#ifndef COV_TEST_FUZZ_LCM_INPUT_HPP
#define COV_TEST_FUZZ_LCM_INPUT_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace covfuzz {

enum Channel : uint8_t {
    kMapNav = 0,        ///< NAV            -> MapCore::on_nav
    kMapSonar = 1,      ///< SONAR          -> MapCore::on_sonar
    kMapVehicle = 2,    ///< VEHICLE        -> MapCore::on_vehicle
    kMapTrajectory = 3, ///< NAV_TRAJECTORY -> MapCore::on_trajectory
    kMirrorTile = 4,    ///< COVERAGE_TILE  -> TileMirror::apply
    kNavDvl = 5,        ///< DVL            -> NavCore::add_dvl
    kNavHeading = 6,    ///< HEADING        -> NavCore::add_heading
    kNavGps = 7,        ///< GPS            -> NavCore::add_gps
    kNavVehicle = 8,    ///< VEHICLE        -> NavCore::add_vehicle
    kMirrorStatus = 9,  ///< COVERAGE_STATUS -> TileMirror::check_status + repair_request
    kMapResync = 10,    ///< COVERAGE_RESYNC -> MapCore::on_resync
    kNavDepth = 11,     ///< DEPTH          -> NavCore::add_depth
    kChannelCount = 12
};

/** The selector for an LCM channel name, or -1 (VEHICLE goes to the map core;
 *  the seed generator writes it twice, once per core). */
inline int channel_of(const std::string &name) {
    if (name == "NAV")
        return kMapNav;
    if (name == "SONAR")
        return kMapSonar;
    if (name == "VEHICLE")
        return kMapVehicle;
    if (name == "NAV_TRAJECTORY")
        return kMapTrajectory;
    if (name == "COVERAGE_TILE")
        return kMirrorTile;
    if (name == "DVL")
        return kNavDvl;
    if (name == "HEADING")
        return kNavHeading;
    if (name == "GPS")
        return kNavGps;
    if (name == "COVERAGE_STATUS")
        return kMirrorStatus;
    if (name == "COVERAGE_RESYNC")
        return kMapResync;
    if (name == "DEPTH")
        return kNavDepth;
    return -1;
}

inline void append_record(std::vector<uint8_t> *out, uint8_t ch, const uint8_t *p, size_t n) {
    if (n > 0xffff)
        n = 0xffff;
    out->push_back(ch);
    out->push_back(static_cast<uint8_t>(n & 0xff));
    out->push_back(static_cast<uint8_t>(n >> 8));
    out->insert(out->end(), p, p + n);
}

} // namespace covfuzz

#endif // COV_TEST_FUZZ_LCM_INPUT_HPP
