// The COVERAGE_TILE payload codec (cov/wire/tile_codec.hpp): format 2 (zstd)
// as covmap writes it, format 1 (zlib) as older writers did, and the formats
// and encodings a reader refuses. The mirror fed either format is the map core's
// map bit for bit.
#include <gtest/gtest.h>

#include <zlib.h>

#include <vector>

#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/mirror.hpp"
#include "cov/wire/tile_codec.hpp"
#include "map_fixture.hpp"

using namespace covtest;

namespace {

// Every publication of a seeded survey (the first one full).
std::vector<cov::MapCollector::Output> publications(uint64_t seed, int legs,
                                                    std::unique_ptr<cov::MapCore> *core) {
    *core = make_core();
    std::vector<cov::MapCollector::Output> outs;
    cov::MapCollector sink;
    (*core)->publish_now(&sink);
    outs.push_back(sink.take());
    for (const auto &e : make_survey(seed, legs).events) {
        feed(**core, e, &sink);
        auto out = sink.take();
        if (!out.tiles.empty() || out.has_status)
            outs.push_back(std::move(out));
    }
    return outs;
}

// t rewritten as a format-1 writer wrote it: zlib level 1 when smaller, else raw.
cov::coverage_tile_t as_format_1(cov::coverage_tile_t t) {
    std::vector<cov_q16_t> v;
    std::string err;
    EXPECT_TRUE(cov::decode_tile_values(t, &v, &err)) << err;
    std::vector<uint8_t> raw(2 * v.size());
    for (size_t i = 0; i < v.size(); i++) {
        raw[2 * i] = static_cast<uint8_t>(v[i] & 0xFFu);
        raw[2 * i + 1] = static_cast<uint8_t>(v[i] >> 8);
    }
    uLongf cap = compressBound(static_cast<uLong>(raw.size()));
    std::vector<uint8_t> z(cap);
    EXPECT_EQ(compress2(z.data(), &cap, raw.data(), static_cast<uLong>(raw.size()), 1), Z_OK);
    z.resize(cap);
    const bool zipped = z.size() < raw.size();
    t.format_version = 1;
    t.encoding =
        zipped ? cov::coverage_tile_t::ENCODING_ZLIB_LE16 : cov::coverage_tile_t::ENCODING_RAW_LE16;
    t.data = zipped ? z : raw;
    t.n_bytes = static_cast<int32_t>(t.data.size());
    return t;
}

// Through the LCM encoding and cov::decode_lcm, as a subscriber or a log reader gets it.
cov::coverage_tile_t over_lcm(const cov::coverage_tile_t &t) {
    std::vector<uint8_t> buf(static_cast<size_t>(t.getEncodedSize()));
    EXPECT_EQ(t.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
    cov::coverage_tile_t back;
    EXPECT_TRUE(cov::decode_lcm(buf.data(), static_cast<uint32_t>(buf.size()), &back));
    return back;
}

// Feed every publication (tiles through `convert`) and check the mirror equals the map.
template <class F>
::testing::AssertionResult mirror_follows(const std::vector<cov::MapCollector::Output> &outs,
                                          cov::MapCore &core, F convert) {
    cov::TileMirror mirror;
    for (const auto &o : outs) {
        for (const auto &t : o.tiles)
            if (mirror.apply(convert(t)) == cov::TileMirror::Result::kInvalid)
                return ::testing::AssertionFailure() << "refused: " << mirror.last_error();
        if (o.has_status && !mirror.check_status(o.status))
            return ::testing::AssertionFailure()
                   << "inexact after publication " << o.status.publication;
    }
    if (cov_grid_equal(mirror.grid(), core.live()) != 1)
        return ::testing::AssertionFailure() << "the mirror differs from the map";
    return ::testing::AssertionSuccess() << mirror.applied() << " tiles applied";
}

} // namespace

TEST(TileCodec, CovmapWritesFormat2ZstdThatDecodesToTheMapsTileValues) {
    // GIVEN every tile a 2-leg survey publishes
    std::unique_ptr<cov::MapCore> core;
    const auto outs = publications(41, 2, &core);
    size_t zstd = 0, n = 0;
    for (const auto &o : outs)
        for (const auto &t : o.tiles) {
            // THEN each is format 2, zstd (or raw where zstd is not smaller)
            ASSERT_EQ(t.format_version, 2);
            ASSERT_TRUE(t.encoding == cov::coverage_tile_t::ENCODING_ZSTD_LE16 ||
                        t.encoding == cov::coverage_tile_t::ENCODING_RAW_LE16);
            zstd += t.encoding == cov::coverage_tile_t::ENCODING_ZSTD_LE16;
            n++;
            // AND re-encoding its values gives the same bytes (deterministic)
            std::vector<cov_q16_t> v;
            std::string err;
            ASSERT_TRUE(cov::decode_tile_values(t, &v, &err)) << err;
            cov::coverage_tile_t again;
            cov::encode_tile_values(v.data(), v.size(), &again);
            ASSERT_EQ(again.data, t.data);
        }
    EXPECT_GT(n, 50u);
    EXPECT_GT(zstd, n / 2);
    // AND a mirror fed them over LCM is the map bit for bit
    EXPECT_TRUE(mirror_follows(outs, *core, over_lcm));
}

TEST(TileCodec, AMirrorFedFormat1ZlibTilesOfAnOldWriterEqualsTheMap) {
    // GIVEN the same publications as a format-1 writer sent them (zlib), over LCM
    std::unique_ptr<cov::MapCore> core;
    const auto outs = publications(42, 2, &core);
    size_t zlib = 0;
    for (const auto &o : outs)
        for (const auto &t : o.tiles)
            zlib += as_format_1(t).encoding == cov::coverage_tile_t::ENCODING_ZLIB_LE16;
    ASSERT_GT(zlib, 10u);
    // THEN this build's mirror reads them and equals the map bit for bit
    EXPECT_TRUE(mirror_follows(
        outs, *core, [](const cov::coverage_tile_t &t) { return over_lcm(as_format_1(t)); }));
}

TEST(TileCodec, AnEncodingItsFormatDoesNotDefineIsRefusedCountedAndNamed) {
    // GIVEN one real zstd tile
    std::unique_ptr<cov::MapCore> core;
    const auto outs = publications(43, 1, &core);
    cov::coverage_tile_t z2;
    for (const auto &o : outs)
        for (const auto &t : o.tiles)
            if (t.encoding == cov::coverage_tile_t::ENCODING_ZSTD_LE16)
                z2 = t;
    ASSERT_EQ(z2.encoding, cov::coverage_tile_t::ENCODING_ZSTD_LE16);
    const std::string name = "tile (" + std::to_string(z2.tx) + ", " + std::to_string(z2.ty) + ")";
    // WHEN it claims format 1 (zstd is format 2's), a zlib tile claims format 2,
    // and a tile claims encoding 7
    cov::coverage_tile_t z1 = z2, zlib2 = as_format_1(z2), e7 = z2;
    z1.format_version = 1;
    zlib2.format_version = 2;
    e7.encoding = 7;
    cov::TileMirror mirror;
    // THEN each is refused, counted as an encoding refusal, and the message names field and value
    EXPECT_EQ(mirror.apply(z1), cov::TileMirror::Result::kInvalid);
    EXPECT_EQ(mirror.last_error(), name + " format_version 1: encoding 2 (zstd) is not one of "
                                          "that format's (0 raw, 1 zlib)");
    EXPECT_EQ(mirror.apply(zlib2), cov::TileMirror::Result::kInvalid);
    EXPECT_EQ(mirror.last_error(), name + " format_version 2: encoding 1 (zlib) is not one of "
                                          "that format's (0 raw, 2 zstd)");
    EXPECT_EQ(mirror.apply(e7), cov::TileMirror::Result::kInvalid);
    EXPECT_NE(mirror.last_error().find("encoding 7 (unknown)"), std::string::npos)
        << mirror.last_error();
    EXPECT_EQ(mirror.encoding_refused(), 3);
    EXPECT_EQ(mirror.format_refused(), 0);
    EXPECT_EQ(mirror.invalid(), 3);
    EXPECT_EQ(mirror.applied(), 0);
    EXPECT_FALSE(mirror.grid()); // nothing was built from them
}

TEST(TileCodec, FormatVersionsOutsideOneToTwoAreRefusedByTheDecoder) {
    // GIVEN a tile of valid values in format 2
    std::vector<cov_q16_t> v(static_cast<size_t>(COV_TILE_CELLS) * 16, COV_Q16_ONE);
    cov::coverage_tile_t t;
    t.tx = 3;
    t.ty = 4;
    cov::encode_tile_values(v.data(), v.size(), &t);
    std::vector<cov_q16_t> out;
    std::string err;
    ASSERT_TRUE(cov::decode_tile_values(t, &out, &err)) << err;
    EXPECT_EQ(out, v);
    // WHEN it claims format 0 or 3
    for (int8_t f : {int8_t{0}, int8_t{3}}) {
        t.format_version = f;
        // THEN it is refused with the field, its value and what this build reads
        EXPECT_FALSE(cov::decode_tile_values(t, &out, &err));
        EXPECT_EQ(err,
                  "tile (3, 4) format_version " + std::to_string(f) + ", this build reads 1 and 2");
    }
}

TEST(TileCodec, AZstdFrameOfAnotherContentSizeIsRefused) {
    // GIVEN a format-2 zstd tile whose frame holds one value fewer than n_values says
    std::vector<cov_q16_t> v(static_cast<size_t>(COV_TILE_CELLS) * 16, 1234);
    cov::coverage_tile_t t, shorter;
    cov::encode_tile_values(v.data(), v.size(), &t);
    cov::encode_tile_values(v.data(), v.size() - 1, &shorter);
    ASSERT_EQ(shorter.encoding, cov::coverage_tile_t::ENCODING_ZSTD_LE16);
    t.data = shorter.data;
    t.n_bytes = shorter.n_bytes;
    // THEN the decoder refuses it and says so
    std::vector<cov_q16_t> out;
    std::string err;
    EXPECT_FALSE(cov::decode_tile_values(t, &out, &err));
    EXPECT_NE(err.find("zstd payload corrupt or not of 32768 bytes"), std::string::npos) << err;
}
