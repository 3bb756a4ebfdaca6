// cov::decode_lcm's array-length pre-check (cov::lcm_arrays_fit): a message
// whose array length fields claim more elements than the buffer holds is
// refused before lcm-gen's decode() resizes a vector to that length. The
// field offsets the pre-check reads are asserted here against the generated
// encoders, so a change of an .lcm type that moves them fails this test.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <string>
#include <vector>

#include <cov/coverage_resync_t.hpp>
#include <cov/coverage_status_t.hpp>
#include <cov/coverage_tile_t.hpp>
#include <cov/mission_t.hpp>
#include <cov/nav_t.hpp>
#include <cov/nav_trajectory_t.hpp>
#include <cov/sonar_t.hpp>
#include <cov/track_t.hpp>

#include "cov/wire/lcm_convert.hpp"

namespace {

template <typename Msg> std::vector<uint8_t> encode(const Msg &m) {
    std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
    EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
    return buf;
}

int32_t be32(const std::vector<uint8_t> &b, size_t off) {
    return static_cast<int32_t>((uint32_t{b.at(off)} << 24) | (uint32_t{b.at(off + 1)} << 16) |
                                (uint32_t{b.at(off + 2)} << 8) | b.at(off + 3));
}

void put_be32(std::vector<uint8_t> *b, size_t off, int32_t v) {
    const auto u = static_cast<uint32_t>(v);
    for (int i = 0; i < 4; ++i)
        b->at(off + static_cast<size_t>(i)) = static_cast<uint8_t>(u >> (24 - 8 * i));
}

constexpr int32_t kHuge = 300000000; // 2.4 GB of doubles, claimed by a 100-byte datagram

} // namespace

TEST(LcmPrecheck, NavLengthFieldsAtTheCheckedOffsets) {
    // GIVEN a NAV with a 4-state vector and its 16-element covariance
    cov::nav_t m{};
    m.n_state = 4;
    m.state.assign(4, 1.0);
    m.n_cov = 16;
    m.cov.assign(16, 2.0);
    std::vector<uint8_t> b = encode(m);
    // THEN the lengths sit where the pre-check reads them and the message decodes
    ASSERT_EQ(be32(b, 96), 4);
    ASSERT_EQ(be32(b, 96 + 4 + 4 * 8), 16);
    cov::nav_t out;
    EXPECT_TRUE(cov::decode_lcm(b.data(), static_cast<uint32_t>(b.size()), &out));
    EXPECT_EQ(out.cov.size(), 16u);
    // WHEN n_cov claims 3e8 elements THEN it is refused (before any allocation)
    std::vector<uint8_t> bad = b;
    put_be32(&bad, 96 + 4 + 4 * 8, kHuge);
    EXPECT_FALSE(cov::lcm_arrays_fit(&out, bad.data(), static_cast<uint32_t>(bad.size())));
    EXPECT_FALSE(cov::decode_lcm(bad.data(), static_cast<uint32_t>(bad.size()), &out));
    // WHEN n_state claims 3e8 THEN refused as well
    bad = b;
    put_be32(&bad, 96, kHuge);
    EXPECT_FALSE(cov::decode_lcm(bad.data(), static_cast<uint32_t>(bad.size()), &out));
    // WHEN the valid message is cut one byte short of its covariance THEN refused by the pre-check
    EXPECT_FALSE(
        cov::lcm_arrays_fit(&out, b.data(), static_cast<uint32_t>(96 + 4 + 32 + 4 + 16 * 8 - 1)));
}

TEST(LcmPrecheck, TrajectorySampleCountAtTheCheckedOffset) {
    // GIVEN a smoothed window of 3 samples
    cov::nav_trajectory_t m{};
    m.n_samples = 3;
    m.samples.resize(3);
    std::vector<uint8_t> b = encode(m);
    ASSERT_EQ(be32(b, 65), 3);
    ASSERT_EQ(b.size(), 65u + 4u + 3u * 72u); // 72 bytes per nav_sample_t, as the pre-check assumes
    cov::nav_trajectory_t out;
    EXPECT_TRUE(cov::decode_lcm(b.data(), static_cast<uint32_t>(b.size()), &out));
    // WHEN n_samples claims 3e8 THEN refused
    put_be32(&b, 65, kHuge);
    EXPECT_FALSE(cov::decode_lcm(b.data(), static_cast<uint32_t>(b.size()), &out));
}

TEST(LcmPrecheck, TileLevelsAndPayloadLengthsAtTheCheckedOffsets) {
    // GIVEN a tile with K = 4 levels and a 10-byte payload
    cov::coverage_tile_t m{};
    m.k = 4;
    m.levels = {0.75, 0.8, 0.9, 0.95};
    m.n_bytes = 10;
    m.data.assign(10, 7);
    std::vector<uint8_t> b = encode(m);
    const size_t nbytes_off = 73 + 4 + 4 * 8 + 13;
    ASSERT_EQ(be32(b, 73), 4);
    ASSERT_EQ(be32(b, nbytes_off), 10);
    cov::coverage_tile_t out;
    EXPECT_TRUE(cov::decode_lcm(b.data(), static_cast<uint32_t>(b.size()), &out));
    // WHEN n_bytes claims 3e8 THEN refused; WHEN k does THEN refused
    std::vector<uint8_t> bad = b;
    put_be32(&bad, nbytes_off, kHuge);
    EXPECT_FALSE(cov::decode_lcm(bad.data(), static_cast<uint32_t>(bad.size()), &out));
    bad = b;
    put_be32(&bad, 73, kHuge);
    EXPECT_FALSE(cov::decode_lcm(bad.data(), static_cast<uint32_t>(bad.size()), &out));
}

namespace {

// GIVEN a message whose string field holds `marker` WHEN its wire length field
// (the int32 before the bytes, counting the NUL) is set to each length below 1
// THEN decode_lcm refuses it; lcm-gen 1.3.1's own guard let INT32_MIN through
// to `len - 1` (signed overflow, then a 2 GiB read past the buffer; the build
// now hardens the headers, cmake/LcmGenHarden.cmake). The unmodified buffer
// and the empty string (length 1) still decode.
template <typename Msg>
void expect_string_lengths_below_one_refused(const Msg &m, const std::string &marker) {
    const std::vector<uint8_t> b = encode(m);
    const auto at = std::search(b.begin(), b.end(), marker.begin(), marker.end());
    ASSERT_NE(at, b.end()) << "marker not in the encoding";
    const size_t len_off = static_cast<size_t>(at - b.begin()) - 4;
    ASSERT_EQ(be32(b, len_off), static_cast<int32_t>(marker.size() + 1));
    Msg out;
    EXPECT_TRUE(cov::decode_lcm(b.data(), static_cast<uint32_t>(b.size()), &out));
    for (const int32_t bad_len : {INT32_MIN, INT32_MIN + 1, -1, 0}) {
        std::vector<uint8_t> bad = b;
        put_be32(&bad, len_off, bad_len);
        Msg o;
        EXPECT_FALSE(cov::decode_lcm(bad.data(), static_cast<uint32_t>(bad.size()), &o))
            << "string length " << bad_len << " accepted";
    }
}

const std::string kMarker = "libcov-marker-string";

// The check above for a message of type Msg whose string field `field` holds the marker.
template <typename Msg> void expect_field_refused(std::string Msg::*field) {
    Msg m{};
    m.*field = kMarker;
    expect_string_lengths_below_one_refused(m, kMarker);
}

} // namespace

TEST(LcmPrecheck, StringLengthsBelowOneAreRefusedInEveryTypeWithAString) {
    expect_field_refused(&cov::coverage_status_t::last_error);
    expect_field_refused(&cov::coverage_resync_t::requester);
    expect_field_refused(&cov::mission_t::planner);
    expect_field_refused(&cov::mission_t::reason);
    expect_field_refused(&cov::sonar_t::curve);
    expect_field_refused(&cov::track_t::reason);
}
