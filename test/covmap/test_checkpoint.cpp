// Checkpoint (map file): bit-identical round trip; truncated or corrupted
// files are refused; covmap starts from an empty map only when told to.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "libcov/mapfile.h"
#include "map_fixture.hpp"

using namespace covtest;

namespace {

std::string tmpdir() {
    char tmpl[] = "/tmp/covmap_ckpt_XXXXXX";
    const char *d = mkdtemp(tmpl);
    return d ? d : "/tmp";
}

std::vector<uint8_t> read_file(const std::string &p) {
    std::ifstream f(p, std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), {});
}

void write_file(const std::string &p, const std::vector<uint8_t> &b) {
    std::ofstream f(p, std::ios::binary);
    f.write(reinterpret_cast<const char *>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::unique_ptr<cov::MapCore> surveyed_core() {
    Survey sv = make_survey(31, 2);
    auto core = make_core();
    for (const auto &e : sv.events)
        feed(*core, e);
    return core;
}

int run(const std::string &cmd) {
    return WEXITSTATUS(std::system(cmd.c_str()));
}

} // namespace

TEST(Checkpoint, RoundTripIsBitIdentical) {
    // GIVEN a map after two folds, saved as a checkpoint
    auto core = surveyed_core();
    const std::string d = tmpdir(), p = d + "/a.covmap";
    cov_mapfile_meta_t meta{core->last_utime(), core->last_window_id(), 44.6, -63.5};
    char err[256] = {0};
    ASSERT_EQ(cov_mapfile_save(p.c_str(), core->base(), &meta, err, sizeof err), COV_OK) << err;
    // WHEN it is loaded and saved again
    cov_grid_t *g = nullptr;
    cov_mapfile_meta_t m2{};
    ASSERT_EQ(cov_mapfile_load(p.c_str(), &g, &m2, err, sizeof err), COV_OK) << err;
    const std::string p2 = d + "/b.covmap";
    ASSERT_EQ(cov_mapfile_save(p2.c_str(), g, &m2, err, sizeof err), COV_OK);
    // THEN the grid, the metadata and the file bytes are identical
    EXPECT_TRUE(cov_grid_equal(g, core->base()));
    EXPECT_EQ(cov_grid_generation(g), cov_grid_generation(core->base()));
    EXPECT_EQ(m2.last_window_id, 1);
    EXPECT_EQ(m2.utime, core->last_utime());
    EXPECT_DOUBLE_EQ(m2.origin_lat_deg, 44.6);
    EXPECT_EQ(read_file(p), read_file(p2));
    EXPECT_FALSE(std::ifstream(p + ".tmp").good()) << "temporary file left behind";
    // AND a core restored from it publishes the same map
    auto fresh = make_core();
    const cov::Input restored = fresh->restore(g, m2.last_window_id, m2.utime);
    ASSERT_TRUE(restored) << restored.reason;
    EXPECT_TRUE(cov_grid_equal(fresh->live(), core->live()));
    cov_grid_destroy(g);
}

TEST(Checkpoint, TruncatedOrCorruptedFilesAreRefused) {
    auto core = surveyed_core();
    uint8_t *buf = nullptr;
    size_t len = 0;
    cov_mapfile_meta_t meta{1, 1, 0, 0};
    ASSERT_EQ(cov_mapfile_encode(core->base(), &meta, &buf, &len), COV_OK);
    std::vector<uint8_t> good(buf, buf + len);
    free(buf);
    char err[256];
    cov_grid_t *g = nullptr;
    // GIVEN every truncation length class, and single flipped bytes everywhere
    for (size_t cut : {size_t(0), size_t(7), size_t(50), len / 2, len - 5, len - 1}) {
        err[0] = 0;
        EXPECT_EQ(cov_mapfile_decode(good.data(), cut, &g, nullptr, err, sizeof err), COV_ECORRUPT)
            << "truncated to " << cut;
        EXPECT_NE(err[0], 0) << "no message for truncation " << cut;
    }
    for (size_t pos = 0; pos < len; pos += len / 97 + 1) {
        std::vector<uint8_t> bad = good;
        bad[pos] ^= 0x10;
        EXPECT_EQ(cov_mapfile_decode(bad.data(), bad.size(), &g, nullptr, err, sizeof err),
                  COV_ECORRUPT)
            << "flipped byte " << pos;
    }
    EXPECT_EQ(g, nullptr);
}

TEST(Checkpoint, CovmapRefusesACorruptCheckpointUnlessToldFresh) {
    const std::string d = tmpdir(), p = d + "/bad.covmap";
    write_file(p, std::vector<uint8_t>(100, 0x42));
    // WHEN covmap starts on the corrupt checkpoint
    const std::string base = std::string(COVMAP_EXE) + " --lcm-url memq:// --checkpoint " + p;
    // THEN it refuses with exit status 1 and a message
    EXPECT_EQ(run(base + " > " + d + "/out.txt 2>&1"), 1);
    std::ifstream f(d + "/out.txt");
    std::string msg((std::istreambuf_iterator<char>(f)), {});
    EXPECT_NE(msg.find("refused"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--fresh"), std::string::npos) << msg;
    // AND with --fresh it starts (and stops cleanly on SIGTERM). --foreground:
    // one SIGTERM, to covmap only; without it timeout signals its process group
    // too, and under load that second SIGTERM can land in the sanitizer's exit-
    // time leak check (suspected in one CI hang of this test, 600 s). -k: a daemon that
    // does not stop fails the test in 30 s instead of hanging it.
    EXPECT_EQ(run("timeout --foreground --preserve-status -k 30 -s TERM 1 " + base + " --fresh > " +
                  d + "/out2.txt 2>&1"),
              0);
    std::ifstream f2(d + "/out2.txt");
    std::string msg2((std::istreambuf_iterator<char>(f2)), {});
    EXPECT_NE(msg2.find("starting empty"), std::string::npos) << msg2;
}
