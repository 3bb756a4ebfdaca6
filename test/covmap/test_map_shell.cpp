// The covmap shell over memq:// produces the same map as the core fed the
// same messages, and its COVERAGE_TILE stream rebuilds it exactly.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include "cov/wire/mirror.hpp"
#include "map_fixture.hpp"
#include "map_shell.hpp"

using namespace covtest;

namespace {
struct TileSink {
    cov::TileMirror mirror;
    int64_t statuses = 0;
    cov::coverage_status_t last{};
    void on_tile(const lcm::ReceiveBuffer *, const std::string &, const cov::coverage_tile_t *t) {
        mirror.apply(*t);
    }
    void on_status(const lcm::ReceiveBuffer *, const std::string &,
                   const cov::coverage_status_t *s) {
        statuses++;
        last = *s;
    }
};

void drain(lcm::LCM &lcm) {
    while (lcm.handleTimeout(0) > 0) {
    }
}
} // namespace

TEST(MapShell, OverMemqEqualsTheCoreAndItsTileStreamRebuildsTheMap) {
    // GIVEN covmap's shell on memq:// and a subscriber mirroring COVERAGE_TILE
    lcm::LCM lcm("memq://");
    ASSERT_TRUE(lcm.good());
    cov::MapShell shell(&lcm, make_core(), cov::MapChannels(), "");
    TileSink sink;
    lcm.subscribe("COVERAGE_TILE", &TileSink::on_tile, &sink);
    lcm.subscribe("COVERAGE_STATUS", &TileSink::on_status, &sink);
    auto direct = make_core();
    // WHEN a 2-leg survey is published on the input channels, plus a message
    // of the wrong type on NAV
    Survey sv = make_survey(41, 2);
    for (const auto &e : sv.events) {
        publish_event(lcm, e);
        drain(lcm);
        feed(*direct, e);
    }
    lcm.publish("NAV", &sv.events[0].sonar); // wrong type: must be dropped, counted
    drain(lcm);
    // THEN the shell's map equals the directly fed core's, bit for bit
    EXPECT_TRUE(cov_grid_equal(shell.core().live(), direct->live()));
    EXPECT_EQ(shell.core().last_window_id(), 1);
    EXPECT_EQ(shell.decode_failures(), 1);
    EXPECT_EQ(shell.core().counters().nav_rejected, 1);
    // AND the mirror rebuilt from COVERAGE_TILE equals it too
    ASSERT_TRUE(sink.mirror.grid());
    EXPECT_TRUE(cov_grid_equal(sink.mirror.grid(), shell.core().live()));
    EXPECT_TRUE(sink.mirror.check_status(sink.last));
    EXPECT_GT(sink.statuses, 50);
}
