// test_covreplay.cpp - covreplay: the robust log reader, the field-by-field
// comparison, replay of the committed regression logs against their goldens,
// determinism, damaged logs, and the command line (exit codes, messages).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cov/mission_t.hpp"
#include "cov/nav_trajectory_t.hpp"
#include "damage.hpp"
#include "lcmlog.hpp"
#include "msgdiff.hpp"
#include "replay.hpp"
#include "replay_config.hpp"

using namespace cov::replay;
namespace fs = std::filesystem;

namespace {

const std::string kData = COV_TEST_DATA; // test/data
const std::string kConfig = kData + "/covreplay.toml";

std::string slurp(const std::string &p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::string scratch(const std::string &name) {
    const fs::path p = fs::path(COV_TEST_SCRATCH) / name;
    fs::create_directories(p);
    return p.string();
}

/** One replay through the library, as the CLI does it. */
struct Replayed {
    bool ok = false;
    std::string err;
    ReplayResult res;
    std::string log_bytes, map_bytes;
};

Replayed replay(const std::string &log, const std::string &out_dir, const ConfigOverrides &ov = {},
                const std::string &config = kConfig) {
    Replayed r;
    LogReader reader;
    if (!reader.open(log, &r.err))
        return r;
    const LogScan scan = scan_log(reader, Channels{});
    LoadedConfig lc;
    load_replay_config(config, ov, scan, &lc);
    std::unique_ptr<Replayer> rp = Replayer::create(lc.cfg, &r.err);
    if (!rp)
        return r;
    LogWriter w;
    const std::string out_log = out_dir + "/replay.lcmlog", map = out_dir + "/map.covmap";
    if (!w.open(out_log, &r.err))
        return r;
    r.res.input = log;
    r.ok = rp->run(reader, scan, &w, &r.res, &r.err) && w.close(&r.err) &&
           save_map(map, rp->map(), lc.cfg.origin, &r.err);
    r.log_bytes = slurp(out_log);
    r.map_bytes = slurp(map);
    return r;
}

struct Cli {
    int status = -1;
    std::string out, err;
};

Cli run_cli(const std::string &args, const std::string &tag) {
    const std::string d = scratch("cli");
    const std::string o = d + "/" + tag + ".out", e = d + "/" + tag + ".err";
    const std::string cmd = std::string(COVREPLAY_EXE) + " " + args + " >" + o + " 2>" + e;
    const int st = std::system(cmd.c_str());
    Cli c;
    c.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    c.out = slurp(o);
    c.err = slurp(e);
    return c;
}

/** The first line that differs between two "key value" texts. */
testing::AssertionResult same_golden(const std::string &got, const std::string &want) {
    std::istringstream a(got), b(want);
    std::string la, lb;
    int n = 0;
    while (true) {
        const bool ga = static_cast<bool>(std::getline(a, la));
        const bool gb = static_cast<bool>(std::getline(b, lb));
        n++;
        if (!ga && !gb)
            return testing::AssertionSuccess();
        if (ga != gb || la != lb)
            return testing::AssertionFailure()
                   << "golden line " << n << ": replay gives '" << (ga ? la : "<end>")
                   << "', golden says '" << (gb ? lb : "<end>")
                   << "' (a deliberate change? run test/data/regen.sh and review the diff)";
    }
}

void write_file(const std::string &p, const std::vector<uint8_t> &b) {
    std::ofstream f(p, std::ios::binary);
    f.write(reinterpret_cast<const char *>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::vector<uint8_t> event_bytes(const char *ch, int64_t ts, const std::vector<uint8_t> &data,
                                 int64_t num = 0) {
    std::vector<uint8_t> b;
    test::put_event(b, num, ts, ch, data.data(), static_cast<uint32_t>(data.size()));
    return b;
}

} // namespace

// ---------------------------------------------------------------- the reader

TEST(LogReader, ReadsWhatLogWriterWrote) {
    // GIVEN a log of three events written by LogWriter
    const std::string p = scratch("reader") + "/three.lcmlog";
    LogWriter w;
    std::string err;
    ASSERT_TRUE(w.open(p, &err)) << err;
    const uint8_t a[3] = {1, 2, 3};
    w.write("A", 10, a, 3);
    w.write("BB", 20, nullptr, 0);
    w.write("A", 30, a, 1);
    ASSERT_TRUE(w.close(&err)) << err;
    // WHEN it is read back
    LogReader r;
    ASSERT_TRUE(r.open(p, &err)) << err;
    LogEvent ev;
    std::vector<std::string> ch;
    std::vector<int64_t> ts, num;
    while (r.next(&ev)) {
        ch.emplace_back(ev.channel);
        ts.push_back(ev.timestamp);
        num.push_back(ev.eventnum);
    }
    // THEN every field round-trips and nothing is reported
    EXPECT_EQ(ch, (std::vector<std::string>{"A", "BB", "A"}));
    EXPECT_EQ(ts, (std::vector<int64_t>{10, 20, 30}));
    EXPECT_EQ(num, (std::vector<int64_t>{0, 1, 2}));
    EXPECT_EQ(r.problem_count(), 0u);
    EXPECT_EQ(r.size(), 3 * kHeaderLen + 1 + 2 + 1 + 3 + 0 + 1);
}

TEST(LogReader, SkipsGarbageAndFalseMagicsReportingOffsetAndSize) {
    // GIVEN event, 13 garbage bytes, event, a false magic with absurd lengths, event
    std::vector<uint8_t> b = event_bytes("X", 1, {9, 9});
    const uint64_t g1 = b.size();
    for (int i = 0; i < 13; i++)
        b.push_back(static_cast<uint8_t>(0x30 + i));
    b.insert(b.end(), {0xED, 0xA1}); // half a magic is garbage too
    const std::vector<uint8_t> e2 = event_bytes("Y", 2, {7});
    b.insert(b.end(), e2.begin(), e2.end());
    const uint64_t g2 = b.size();
    test::put_be(b, kLogMagic, 4);
    for (int i = 0; i < 24; i++)
        b.push_back(0xff); // channel length 2^32-1
    const std::vector<uint8_t> e3 = event_bytes("Z", 3, {});
    b.insert(b.end(), e3.begin(), e3.end());
    const std::string p = scratch("reader") + "/garbage.lcmlog";
    write_file(p, b);
    // WHEN it is read
    LogReader r;
    std::string err;
    ASSERT_TRUE(r.open(p, &err));
    LogEvent ev;
    std::string chans;
    while (r.next(&ev))
        chans += std::string(ev.channel);
    // THEN the three events survive and both garbage regions are reported exactly
    EXPECT_EQ(chans, "XYZ");
    ASSERT_EQ(r.problems().size(), 2u);
    EXPECT_EQ(r.problems()[0].offset, g1);
    EXPECT_EQ(r.problems()[0].bytes, 15u);
    EXPECT_EQ(r.problems()[1].offset, g2);
    EXPECT_EQ(r.problems()[1].bytes, 28u);
    EXPECT_EQ(r.garbage_bytes(), 43u);
    EXPECT_FALSE(r.truncated());
}

TEST(LogReader, TruncatedLastEventIsReportedWithItsChannelAndEndsCleanly) {
    // GIVEN a good event followed by one cut in its data, and one cut in its header
    std::vector<uint8_t> b = event_bytes("GOOD", 1, {1, 2, 3});
    const uint64_t off = b.size();
    std::vector<uint8_t> cut = event_bytes("DVL", 2, std::vector<uint8_t>(100, 4));
    std::vector<uint8_t> b1 = b;
    b1.insert(b1.end(), cut.begin(), cut.begin() + 60);
    std::vector<uint8_t> b2 = b;
    b2.insert(b2.end(), cut.begin(), cut.begin() + 10);
    for (int k = 0; k < 2; k++) {
        const std::string p = scratch("reader") + "/trunc" + std::to_string(k) + ".lcmlog";
        write_file(p, k == 0 ? b1 : b2);
        LogReader r;
        std::string err;
        ASSERT_TRUE(r.open(p, &err));
        LogEvent ev;
        int n = 0;
        while (r.next(&ev))
            n++;
        // THEN the good event is read; the cut one is one "truncated" problem
        EXPECT_EQ(n, 1);
        ASSERT_EQ(r.problems().size(), 1u);
        EXPECT_EQ(r.problems()[0].kind, LogProblem::Kind::kTruncated);
        EXPECT_EQ(r.problems()[0].offset, off);
        EXPECT_EQ(r.problems()[0].channel, k == 0 ? "DVL" : "");
        EXPECT_TRUE(r.truncated());
        EXPECT_FALSE(r.next(&ev)); // and stays at the end
    }
}

TEST(LogReader, EmptyFileAndPureGarbage) {
    const std::string d = scratch("reader");
    write_file(d + "/empty.lcmlog", {});
    write_file(d + "/junk.lcmlog", std::vector<uint8_t>(1000, 0xED));
    LogReader r;
    std::string err;
    LogEvent ev;
    ASSERT_TRUE(r.open(d + "/empty.lcmlog", &err));
    EXPECT_FALSE(r.next(&ev));
    EXPECT_EQ(r.problem_count(), 0u);
    ASSERT_TRUE(r.open(d + "/junk.lcmlog", &err));
    EXPECT_FALSE(r.next(&ev));
    EXPECT_EQ(r.garbage_regions(), 1u);
    EXPECT_EQ(r.garbage_bytes(), 1000u);
    EXPECT_FALSE(r.open(d + "/does-not-exist.lcmlog", &err));
    EXPECT_NE(err.find("does-not-exist"), std::string::npos) << err;
}

// ---------------------------------------------------------------- comparison

TEST(MsgDiff, NamesTheFirstDifferingFieldOfATrajectorySample) {
    cov::nav_trajectory_t a{};
    a.n_samples = 3;
    a.samples.resize(3);
    cov::nav_trajectory_t b = a;
    b.samples[2].y_m = 1.5;
    std::vector<uint8_t> ba(static_cast<size_t>(a.getEncodedSize())), bb(ba.size());
    a.encode(ba.data(), 0, static_cast<int>(ba.size()));
    b.encode(bb.data(), 0, static_cast<int>(bb.size()));
    EXPECT_EQ(diff_messages(ba.data(), static_cast<uint32_t>(ba.size()), ba.data(),
                            static_cast<uint32_t>(ba.size())),
              "");
    EXPECT_EQ(diff_messages(ba.data(), static_cast<uint32_t>(ba.size()), bb.data(),
                            static_cast<uint32_t>(bb.size())),
              "samples[2].y_m: replayed 0 vs logged 1.5");
    EXPECT_STREQ(type_name_of(cov::nav_trajectory_t::getHash()), "cov.nav_trajectory_t");
    EXPECT_EQ(type_name_of(0x1234), nullptr);
}

TEST(MsgDiff, MissionDecisionTimeIsWallClockAndNotCompared) {
    cov::mission_t a{};
    cov::mission_t b = a;
    b.decision_ms = 12.5;
    std::vector<uint8_t> ba(static_cast<size_t>(a.getEncodedSize())), bb(ba.size());
    a.encode(ba.data(), 0, static_cast<int>(ba.size()));
    b.encode(bb.data(), 0, static_cast<int>(bb.size()));
    EXPECT_EQ(diff_messages(ba.data(), static_cast<uint32_t>(ba.size()), bb.data(),
                            static_cast<uint32_t>(bb.size())),
              "");
    b.offset_m = 3;
    b.encode(bb.data(), 0, static_cast<int>(bb.size()));
    EXPECT_EQ(diff_messages(ba.data(), static_cast<uint32_t>(ba.size()), bb.data(),
                            static_cast<uint32_t>(bb.size())),
              "offset_m: replayed 0 vs logged 3");
}

// ---------------------------------------------------------------- regression logs

class Golden : public testing::TestWithParam<const char *> {};

TEST_P(Golden, ReplayMatchesTheCommittedGoldenAndTheLoggedChannels) {
    // GIVEN a committed covmission log (COVERAGE_TILE and TRUTH stripped)
    const std::string name = GetParam();
    const std::string log = kData + "/" + name + ".lcmlog";
    // WHEN it is replayed
    Replayed r = replay(log, scratch("golden_" + name));
    ASSERT_TRUE(r.ok) << r.err;
    // THEN the deterministic numbers equal the golden, no damage is seen, and
    // every derived channel the log holds is regenerated identically
    EXPECT_TRUE(same_golden(golden_text(r.res), slurp(kData + "/" + name + ".golden")));
    EXPECT_EQ(r.res.decode_failure_count, 0);
    EXPECT_EQ(r.res.garbage_regions, 0);
    EXPECT_TRUE(r.res.identical) << r.res.first_difference.channel << " #"
                                 << r.res.first_difference.index << ": "
                                 << r.res.first_difference.field;
    EXPECT_FALSE(r.res.checks.at("COVERAGE_TILE").present);
    EXPECT_GT(r.res.checks.at("NAV").identical, 100);
    EXPECT_GT(r.res.outputs.at("COVERAGE_TILE"), 0);
}

INSTANTIATE_TEST_SUITE_P(Logs, Golden, testing::Values("adaptive", "lawnmower", "sand_confident"));

TEST(Replay, TwiceGivesByteIdenticalLogAndMap) {
    const std::string log = kData + "/adaptive.lcmlog";
    Replayed a = replay(log, scratch("twice_a"));
    Replayed b = replay(log, scratch("twice_b"));
    ASSERT_TRUE(a.ok && b.ok) << a.err << b.err;
    EXPECT_GT(a.log_bytes.size(), 100000u);
    EXPECT_TRUE(a.log_bytes == b.log_bytes) << "replay.lcmlog differs between two runs";
    EXPECT_TRUE(a.map_bytes == b.map_bytes) << "map.covmap differs between two runs";
    EXPECT_EQ(a.res.map_crc, b.res.map_crc);
}

TEST(Replay, DamagedCopyReportsEveryProblemAndReplaysEverythingElse) {
    // GIVEN a damaged copy of a regression log (damage.hpp: garbage twice, two
    // undecodable NAV_TRAJECTORY, an unknown channel, a truncated tail)
    const std::string d = scratch("damage");
    const std::string clean = kData + "/lawnmower.lcmlog", bad = d + "/damaged.lcmlog";
    test::DamageManifest m;
    std::string err;
    ASSERT_TRUE(test::write_damaged_copy(clean, bad, &m, &err)) << err;
    // WHEN both are replayed
    Replayed c = replay(clean, scratch("damage_clean"));
    Replayed r = replay(bad, scratch("damage_bad"));
    ASSERT_TRUE(c.ok && r.ok) << c.err << r.err;
    // THEN each problem is reported where it is
    ASSERT_EQ(r.res.problems.size(), 3u);
    for (int i = 0; i < 2; i++) {
        EXPECT_EQ(r.res.problems[i].kind, LogProblem::Kind::kGarbage);
        EXPECT_EQ(r.res.problems[i].offset, m.garbage[i].first);
        EXPECT_EQ(r.res.problems[i].bytes, m.garbage[i].second);
    }
    EXPECT_EQ(r.res.problems[2].kind, LogProblem::Kind::kTruncated);
    EXPECT_EQ(r.res.problems[2].offset, m.truncated_offset);
    EXPECT_EQ(r.res.problems[2].channel, "DVL");
    ASSERT_EQ(r.res.decode_failure_count, 2);
    for (int i = 0; i < 2; i++) {
        EXPECT_EQ(r.res.decode_failures[i].channel, "NAV_TRAJECTORY");
        EXPECT_EQ(r.res.decode_failures[i].offset, m.undecodable[i]);
    }
    EXPECT_NE(r.res.decode_failures[0].why.find("fingerprint"), std::string::npos);
    EXPECT_EQ(r.res.unknown_events, 1);
    EXPECT_EQ(r.res.channels.at("ACME_PAYLOAD").role, "unknown");
    // AND everything else replays as from the clean log: same counts, same bytes
    EXPECT_EQ(r.res.events, c.res.events + 1);
    EXPECT_EQ(r.res.input_events, c.res.input_events);
    EXPECT_EQ(r.res.outputs, c.res.outputs);
    EXPECT_TRUE(r.log_bytes == c.log_bytes) << "derived channels differ from the clean replay";
    EXPECT_TRUE(r.map_bytes == c.map_bytes);
    // AND the comparison skips only the two undecodable recorded messages
    EXPECT_TRUE(r.res.identical) << r.res.first_difference.field;
    EXPECT_EQ(r.res.checks.at("NAV_TRAJECTORY").not_compared, 2);
}

TEST(Replay, LogWithoutInputChannelsIsRefusedWithAClearMessage) {
    // GIVEN a log that holds only derived channels
    const std::string p = scratch("noinput") + "/derived_only.lcmlog";
    {
        LogReader r;
        LogWriter w;
        std::string err;
        ASSERT_TRUE(r.open(kData + "/adaptive.lcmlog", &err) && w.open(p, &err)) << err;
        LogEvent ev;
        while (r.next(&ev))
            if (ev.channel == "NAV" || ev.channel == "COVERAGE_STATUS")
                w.write(ev.channel, ev.timestamp, ev.data, ev.size);
        ASSERT_TRUE(w.close(&err));
    }
    Replayed r = replay(p, scratch("noinput_out"));
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.err.find("none of the input channels"), std::string::npos) << r.err;
    // and on the command line: exit 2 with that message
    const Cli c =
        run_cli("--config " + kConfig + " -o " + scratch("noinput_cli") + " " + p, "noinput");
    EXPECT_EQ(c.status, 2);
    EXPECT_NE(c.err.find("none of the input channels"), std::string::npos) << c.err;
}

// ---------------------------------------------------------------- command line

TEST(Cli, HelpAndVersion) {
    Cli c = run_cli("--help", "help");
    EXPECT_EQ(c.status, 0);
    EXPECT_NE(c.out.find("usage: covreplay"), std::string::npos);
    EXPECT_NE(c.out.find("--check"), std::string::npos);
    c = run_cli("--version", "version");
    EXPECT_EQ(c.status, 0);
    EXPECT_NE(c.out.find("covreplay "), std::string::npos);
}

TEST(Cli, BadValuesExit2NamingTheValue) {
    const std::string log = kData + "/adaptive.lcmlog";
    struct Case {
        std::string args, needle;
    } cases[] = {
        {"--planner zigzag " + log, "--planner 'zigzag'"},
        {"--stop-rule never " + log, "--stop-rule 'never'"},
        {"--channel WHAT=X " + log, "--channel 'WHAT=X'"},
        {"--channel DVL " + log, "--channel 'DVL'"},
        {"--seabed mud-3m --config " + kConfig + " -o " + scratch("bad") + " " + log, "mud-3m"},
        {"--config /nonexistent.toml " + log, "/nonexistent.toml"},
        {scratch("bad") + "/missing.lcmlog", "missing.lcmlog"},
        {"", "no LOG"},
        {"--bogus " + log, "unrecognized"},
    };
    int i = 0;
    for (const Case &k : cases) {
        const Cli c = run_cli(k.args, "bad" + std::to_string(i++));
        EXPECT_EQ(c.status, 2) << k.args;
        EXPECT_NE(c.err.find(k.needle), std::string::npos) << k.args << " -> " << c.err;
    }
}

TEST(Cli, InfoListsChannelsCountsRatesAndTypes) {
    const Cli c = run_cli("--info " + kData + "/adaptive.lcmlog", "info");
    EXPECT_EQ(c.status, 0) << c.err;
    for (const char *s : {"DVL",
                          "cov.dvl_t",
                          "HEADING",
                          "cov.heading_t",
                          "GPS",
                          "cov.gps_t",
                          "VEHICLE",
                          "cov.vehicle_t",
                          "SONAR",
                          "cov.sonar_t",
                          "NAV ",
                          "cov.nav_t",
                          "NAV_TRAJECTORY",
                          "cov.nav_trajectory_t",
                          "COVERAGE_STATUS",
                          "cov.coverage_status_t",
                          "MISSION",
                          "cov.mission_t",
                          "TRACK",
                          "cov.track_t",
                          "time span",
                          "damage: none"})
        EXPECT_NE(c.out.find(s), std::string::npos) << s << " missing in:\n" << c.out;
    // DVL at 5 Hz, HEADING at 10 Hz (the scenario's sensor rates)
    EXPECT_NE(c.out.find(" 5.000 "), std::string::npos) << c.out;
    EXPECT_NE(c.out.find(" 10.000 "), std::string::npos) << c.out;
    EXPECT_EQ(c.out.find("TRUTH"), std::string::npos); // stripped from the committed logs
}

TEST(Cli, InfoReportsDamage) {
    const std::string d = scratch("info_damage");
    test::DamageManifest m;
    std::string err;
    ASSERT_TRUE(test::write_damaged_copy(kData + "/adaptive.lcmlog", d + "/bad.lcmlog", &m, &err));
    const Cli c = run_cli("--info " + d + "/bad.lcmlog", "info_damage");
    EXPECT_EQ(c.status, 0);
    EXPECT_NE(c.out.find("2 garbage regions (85 bytes skipped), truncated last event"),
              std::string::npos)
        << c.out;
    EXPECT_NE(c.out.find("ACME_PAYLOAD"), std::string::npos);
    EXPECT_NE(c.out.find("offset " + std::to_string(m.garbage[0].first)), std::string::npos);
}

TEST(Cli, InfoCountsTheMessagesALogLostOnFixedRateChannels) {
    // GIVEN the committed log (complete) and a copy of it without HEADING
    // events 100-102 and DVL event 50, as a recorder that fell behind leaves it
    const std::string d = scratch("info_lost");
    LogReader r;
    LogWriter w;
    std::string err;
    ASSERT_TRUE(r.open(kData + "/adaptive.lcmlog", &err)) << err;
    ASSERT_TRUE(w.open(d + "/lost.lcmlog", &err)) << err;
    LogEvent ev;
    int heading = 0, dvl = 0;
    while (r.next(&ev)) {
        const std::string ch(ev.channel);
        if (ch == "HEADING" && heading++ >= 100 && heading <= 103)
            continue;
        if (ch == "DVL" && dvl++ == 50)
            continue;
        w.write(ev.channel, ev.timestamp, ev.data, ev.size);
    }
    ASSERT_TRUE(w.close(&err)) << err;
    // WHEN covreplay --info reads each
    const Cli full = run_cli("--info " + kData + "/adaptive.lcmlog", "info_full");
    const Cli lost = run_cli("--info " + d + "/lost.lcmlog", "info_lost");
    // THEN the complete log has none missing; the copy names both channels
    // with their counts at their message-time steps, and the total
    ASSERT_EQ(full.status, 0) << full.err;
    ASSERT_EQ(lost.status, 0) << lost.err;
    EXPECT_NE(full.out.find("fixed-rate channels: 0 messages missing"), std::string::npos)
        << full.out;
    EXPECT_NE(lost.out.find("fixed-rate channels: 4 messages missing"), std::string::npos)
        << lost.out;
    auto row = [&](const std::string &ch) {
        const size_t at = lost.out.find("\n" + ch + " ");
        return at == std::string::npos
                   ? std::string()
                   : lost.out.substr(at + 1, lost.out.find('\n', at + 1) - at - 1);
    };
    EXPECT_NE(row("HEADING").find(" 0.100        3 "), std::string::npos) << row("HEADING");
    EXPECT_NE(row("DVL").find(" 0.200        1 "), std::string::npos) << row("DVL");
}

TEST(Cli, DamagedLogReplaysAndNamesOffsetsAndChannels) {
    const std::string d = scratch("cli_damage");
    test::DamageManifest m;
    std::string err;
    ASSERT_TRUE(test::write_damaged_copy(kData + "/adaptive.lcmlog", d + "/bad.lcmlog", &m, &err));
    const Cli c = run_cli("--check --config " + kConfig + " -o " + d + "/out " + d + "/bad.lcmlog",
                          "cli_damage");
    EXPECT_EQ(c.status, 0) << c.out << c.err;
    EXPECT_NE(c.err.find("offset " + std::to_string(m.undecodable[0]) + ": NAV_TRAJECTORY"),
              std::string::npos)
        << c.err;
    EXPECT_NE(c.err.find("offset " + std::to_string(m.truncated_offset) +
                         ": truncated last event on DVL"),
              std::string::npos)
        << c.err;
    EXPECT_NE(c.out.find("--check: identical"), std::string::npos) << c.out;
    const std::string js = slurp(d + "/out/summary.json");
    EXPECT_NE(js.find("\"unknown_events\": 1"), std::string::npos);
    EXPECT_NE(js.find("\"realtime_factor\""), std::string::npos);
    EXPECT_NE(js.find("\"map_crc32\""), std::string::npos);
}

TEST(Cli, CheckReportsTheFirstDifferenceAndExits1) {
    // GIVEN the adaptive log replayed with another planner seabed: its decisions differ
    const Cli c = run_cli("--check --seabed sand-10m --config " + kConfig + " -o " +
                              scratch("cli_diff") + " " + kData + "/adaptive.lcmlog",
                          "cli_diff");
    EXPECT_EQ(c.status, 1) << c.out << c.err;
    EXPECT_NE(c.out.find("first difference on MISSION message #0 at utime"), std::string::npos)
        << c.out;
}

TEST(Cli, OpenLoopTakesTracksFromTheLogAndRunsNoPlanner) {
    const std::string d = scratch("open_loop");
    const Cli c = run_cli("--open-loop --check --config " + kConfig + " -o " + d + " " + kData +
                              "/lawnmower.lcmlog",
                          "open_loop");
    EXPECT_EQ(c.status, 0) << c.out << c.err;
    // the map side is still identical; MISSION / TRACK are not derived, so not compared
    EXPECT_NE(c.out.find("--check: identical (COVERAGE_STATUS"), std::string::npos) << c.out;
    EXPECT_EQ(c.out.find("MISSION 4/4"), std::string::npos) << c.out;
    const std::string js = slurp(d + "/summary.json");
    EXPECT_NE(js.find("\"mode\": \"open-loop\""), std::string::npos);
    // no decision of its own; the log's tracks copied (as many as the log holds)
    EXPECT_NE(js.find("\"decisions\": 0, \"tracks\": "), std::string::npos) << js;
    const std::string golden = slurp(kData + "/lawnmower.golden");
    const size_t at = golden.find("channel.TRACK ");
    ASSERT_NE(at, std::string::npos);
    const std::string n = golden.substr(at + 14, golden.find(' ', at + 14) - at - 14);
    EXPECT_NE(js.find("\"decisions\": 0, \"tracks\": " + n + ","), std::string::npos) << js;
    EXPECT_NE(js.find("\"TRACK\": " + n), std::string::npos) << js;
}

#ifdef COVMISSION_EXE
namespace {

/// covreplay.toml cut to `secs` of mission (max_mission_s is its last key).
std::string mission_config(int secs) {
    std::string cfg = slurp(kConfig);
    const size_t at = cfg.find("max_mission_s = ");
    EXPECT_NE(at, std::string::npos);
    return cfg.substr(0, at) + "max_mission_s = " + std::to_string(secs) + "\n";
}

/// covmission, seed 7, with the config file `toml`, writing into dir/m.
void run_covmission(const std::string &dir, const std::string &toml) {
    const std::string mcmd = std::string(COVMISSION_EXE) + " --config " + toml + " --out " + dir +
                             "/m --no-images --quiet --seed 7 >" + dir + "/m.out 2>&1";
    ASSERT_EQ(std::system(mcmd.c_str()), 0) << slurp(dir + "/m.out");
}

} // namespace

TEST(Cli, CovmissionLogReplaysByteIdenticallyUnderCheck) {
    // GIVEN a fresh covmission log with every channel (tiles included), 200 s
    const std::string d = scratch("mission");
    std::ofstream(d + "/short.toml") << mission_config(200);
    ASSERT_NO_FATAL_FAILURE(run_covmission(d, d + "/short.toml"));
    // WHEN covreplay --check replays it
    const Cli c =
        run_cli("--check --config " + d + "/short.toml -o " + d + "/r " + d + "/m/mission.lcmlog",
                "mission");
    // THEN every derived channel is identical, and so is the final map file
    EXPECT_EQ(c.status, 0) << c.out << c.err;
    EXPECT_NE(c.out.find("--check: identical (COVERAGE_STATUS"), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("COVERAGE_TILE"), std::string::npos) << c.out;
    EXPECT_TRUE(slurp(d + "/r/map.covmap") == slurp(d + "/m/map.covmap"))
        << "replayed map.covmap differs from covmission's";
}

TEST(Cli, CovmissionTimeoutDecisionsAreRederivedNotReadFromTheLog) {
    // GIVEN a covmission log in which every GPS fix is an outlier, so no
    // smoothed window ever follows a track: each decision after a track is
    // taken by the no-window timeout (60 s of VEHICLE time)
    const std::string d = scratch("timeout");
    std::string cfg = mission_config(500);
    const std::string outliers = "gps_outlier_prob = 0.03";
    const size_t g = cfg.find(outliers);
    ASSERT_NE(g, std::string::npos);
    cfg.replace(g, outliers.size(), "gps_outlier_prob = 1.0");
    std::ofstream(d + "/c60.toml") << cfg;
    const size_t plan = cfg.find("[plan]\n");
    ASSERT_NE(plan, std::string::npos);
    std::ofstream(d + "/c30.toml")
        << cfg.substr(0, plan + 7) + "no_window_timeout_s = 30\n" + cfg.substr(plan + 7);
    ASSERT_NO_FATAL_FAILURE(run_covmission(d, d + "/c60.toml"));
    // WHEN covreplay --check replays it with the same config
    const Cli c = run_cli(
        "--check --config " + d + "/c60.toml -o " + d + "/r " + d + "/m/mission.lcmlog", "t60");
    // THEN no window was smoothed, and it took the same decisions at the same
    // times (MISSION and TRACK identical): the start and two timeouts
    EXPECT_EQ(c.status, 0) << c.out << c.err;
    EXPECT_NE(c.out.find("--check: identical (COVERAGE_STATUS"), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("MISSION 3/3"), std::string::npos) << c.out;
    const std::string summary = slurp(d + "/r/summary.json");
    EXPECT_NE(summary.find("\"windows_published\": 0"), std::string::npos) << summary;
    // AND replayed with a 30 s timeout, it decides earlier than the log did:
    // the difference is reported, on MISSION
    const Cli other = run_cli(
        "--check --config " + d + "/c30.toml -o " + d + "/r30 " + d + "/m/mission.lcmlog", "t30");
    EXPECT_EQ(other.status, 1) << other.out << other.err;
    EXPECT_NE(other.out.find("MISSION"), std::string::npos) << other.out;
}
#endif
