// covnav over LCM: the shell over memq:// in-process, and the covnav binary over
// real UDP multicast (ttl=0), produce the same NAV stream as the core fed the
// same messages.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <lcm/lcm-cpp.hpp>
#include <thread>

#include "cov/common/toml_table.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/nav_convert.hpp"
#include "covnav/nav_config.hpp"
#include "covnav/nav_shell.hpp"
#include "nav_scenario.hpp"

namespace cov::test {
namespace {

// Records the simulator's messages as encoded LCM (channel, bytes) in order.
struct Recorder : sim::SimSink {
    std::vector<std::pair<std::string, std::vector<uint8_t>>> msgs;
    template <typename M> void add(const std::string &ch, const M &m) {
        std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
        m.encode(b.data(), 0, static_cast<int>(b.size()));
        msgs.emplace_back(ch, std::move(b));
    }
    void on_heading(const HeadingSample &s) override { add("HEADING", to_lcm(s)); }
    void on_dvl(const DvlSample &s) override { add("DVL", to_lcm(s)); }
    void on_vehicle(const VehicleSample &s) override { add("VEHICLE", to_lcm(s)); }
    void on_gps(const GpsSample &s, bool) override { add("GPS", to_lcm(s)); }
};

Recorder record(double seconds) {
    sim::SimParams sp;
    sp.seed = 31;
    sim::Sim s(sp);
    s.command_track(one_track()[0]);
    Recorder r;
    s.step_to(sp.start_utime + static_cast<int64_t>(seconds * 1e6), r);
    return r;
}

// The reference: the core fed the decoded messages directly.
std::vector<cov::nav_t> reference(const Recorder &rec, const nav::NavParams &p,
                                  const GeoOrigin &o) {
    struct Sink : nav::NavSink {
        std::vector<cov::nav_t> out;
        void on_nav(const nav::NavEstimate &e) override { out.push_back(nav::to_nav_msg(e)); }
    } sink;
    nav::NavCore core(p, o);
    for (const auto &[ch, b] : rec.msgs) {
        const uint32_t n = static_cast<uint32_t>(b.size());
        if (ch == "DVL") {
            cov::dvl_t m;
            decode_lcm(b.data(), n, &m);
            core.add_dvl(from_lcm(m), &sink);
        } else if (ch == "HEADING") {
            cov::heading_t m;
            decode_lcm(b.data(), n, &m);
            core.add_heading(from_lcm(m));
        } else if (ch == "GPS") {
            cov::gps_t m;
            decode_lcm(b.data(), n, &m);
            core.add_gps(from_lcm(m), &sink);
        } else if (ch == "VEHICLE") {
            cov::vehicle_t m;
            decode_lcm(b.data(), n, &m);
            core.add_vehicle(from_lcm(m));
        }
    }
    return sink.out;
}

struct NavCollector {
    std::vector<cov::nav_t> nav;
    int status = 0, traj = 0;
    void on_nav(const lcm::ReceiveBuffer *, const std::string &, const cov::nav_t *m) {
        nav.push_back(*m);
    }
    void on_status(const lcm::ReceiveBuffer *, const std::string &, const cov::nav_status_t *) {
        ++status;
    }
    void on_traj(const lcm::ReceiveBuffer *, const std::string &, const cov::nav_trajectory_t *) {
        ++traj;
    }
};

testing::AssertionResult SameNav(const std::vector<cov::nav_t> &a,
                                 const std::vector<cov::nav_t> &b) {
    if (a.size() != b.size())
        return testing::AssertionFailure() << "NAV count " << a.size() << " vs " << b.size();
    for (size_t i = 0; i < a.size(); ++i) {
        if (a[i].utime != b[i].utime || a[i].x_m != b[i].x_m || a[i].y_m != b[i].y_m ||
            a[i].heading_rad != b[i].heading_rad || a[i].cov != b[i].cov ||
            a[i].status != b[i].status || a[i].window_id != b[i].window_id)
            return testing::AssertionFailure() << "NAV message " << i << " differs";
    }
    return testing::AssertionSuccess();
}

TEST(NavLcm, ShellOverMemqMatchesCore) {
    // GIVEN 200 s of simulated sensor messages (fix, dive, track, fix)
    const Recorder rec = record(200.0);
    const nav::NavParams p;
    const GeoOrigin o;
    const std::vector<cov::nav_t> ref = reference(rec, p, o);
    ASSERT_GT(ref.size(), 500u);
    // WHEN they are published on memq:// to the covnav shell
    lcm::LCM lcm("memq://");
    ASSERT_TRUE(lcm.good());
    nav::NavShell shell(&lcm, p, o, nav::NavChannels{});
    NavCollector col;
    lcm.subscribe("NAV", &NavCollector::on_nav, &col);
    lcm.subscribe("NAV_TRAJECTORY", &NavCollector::on_traj, &col);
    for (const auto &[ch, b] : rec.msgs) {
        lcm.publish(ch, b.data(), static_cast<unsigned>(b.size()));
        while (lcm.handleTimeout(0) > 0) {
        }
    }
    // THEN the NAV stream is identical, trajectories were published, nothing failed
    EXPECT_TRUE(SameNav(col.nav, ref));
    EXPECT_GT(col.traj, 0);
    EXPECT_EQ(shell.decode_errors(), 0);
}

TEST(NavLcm, ShellCountsUndecodableMessages) {
    // GIVEN the shell on memq WHEN garbage arrives on its input channels
    lcm::LCM lcm("memq://");
    nav::NavShell shell(&lcm, nav::NavParams{}, GeoOrigin{}, nav::NavChannels{});
    const uint8_t junk[5] = {1, 2, 3, 4, 5};
    for (const char *ch : {"DVL", "HEADING", "GPS", "VEHICLE"})
        lcm.publish(ch, junk, 5);
    while (lcm.handleTimeout(0) > 0) {
    }
    // THEN each is counted as a decode error and the core is untouched
    EXPECT_EQ(shell.decode_errors(), 4);
    EXPECT_FALSE(shell.core().initialised());
}

TEST(NavLcm, DaemonOverUdpmMatchesCore) {
    // GIVEN the covnav binary on real UDP multicast (ttl=0), private channel names
    const std::string url = "udpm://239.255.76.67:7677?ttl=0";
    const std::string pre = "T3_" + std::to_string(getpid()) + "_";
    const Recorder rec = record(60.0);
    const nav::NavConfig cfg = nav::load_nav_config(parse_toml_file(COV_TEST_CONFIG));
    const std::vector<cov::nav_t> ref = reference(rec, cfg.params, cfg.origin);
    ASSERT_GT(ref.size(), 100u);
    lcm::LCM lcm(url);
    ASSERT_TRUE(lcm.good());
    NavCollector col;
    lcm.subscribe(pre + "NAV", &NavCollector::on_nav, &col);
    lcm.subscribe(pre + "NAV_STATUS", &NavCollector::on_status, &col);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string a[] = {"--dvl-channel=" + pre + "DVL",
                                 "--heading-channel=" + pre + "HEADING",
                                 "--gps-channel=" + pre + "GPS",
                                 "--vehicle-channel=" + pre + "VEHICLE",
                                 "--nav-channel=" + pre + "NAV",
                                 "--status-channel=" + pre + "NAV_STATUS",
                                 "--trajectory-channel=" + pre + "NAV_TRAJECTORY"};
        execl(COVNAV_PATH, "covnav", "--config", COV_TEST_CONFIG, "--lcm-url", url.c_str(),
              a[0].c_str(), a[1].c_str(), a[2].c_str(), a[3].c_str(), a[4].c_str(), a[5].c_str(),
              a[6].c_str(), static_cast<char *>(nullptr));
        _exit(127);
    }
    auto pump = [&](double seconds, const std::function<bool()> &done) {
        const auto t_end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < t_end && !done())
            lcm.handleTimeout(20);
    };
    // WHEN it is up (first NAV_STATUS) and the recorded messages are published, paced
    pump(10.0, [&] { return col.status > 0; });
    ASSERT_GT(col.status, 0) << "covnav did not start";
    for (const auto &[ch, b] : rec.msgs) {
        lcm.publish(pre + ch, b.data(), static_cast<unsigned>(b.size()));
        std::this_thread::sleep_for(std::chrono::microseconds(300));
        lcm.handleTimeout(0);
    }
    pump(10.0, [&] { return col.nav.size() >= ref.size(); });
    // THEN the NAV stream equals the core's, and SIGTERM stops the daemon cleanly
    EXPECT_TRUE(SameNav(col.nav, ref));
    kill(pid, SIGTERM);
    int st = 0;
    waitpid(pid, &st, 0);
    EXPECT_TRUE(WIFEXITED(st));
    EXPECT_EQ(WEXITSTATUS(st), 0);
}

TEST(NavConfig, DefaultFileLoadsAndBadKeysAreRefusedByName) {
    // GIVEN the shipped config WHEN loaded THEN it matches the compiled defaults
    const nav::NavConfig c = nav::load_nav_config(parse_toml_file(COV_TEST_CONFIG));
    EXPECT_DOUBLE_EQ(c.params.gps_gate_chi2, nav::NavParams{}.gps_gate_chi2);
    EXPECT_DOUBLE_EQ(c.params.bias_rw_rad_per_sqrt_s, nav::NavParams{}.bias_rw_rad_per_sqrt_s);
    // AND an unknown key or an out-of-range value is refused, naming the key
    try {
        nav::load_nav_config(parse_toml_string("[nav]\ngps_gate = 3.0\n"));
        ADD_FAILURE() << "unknown key accepted";
    } catch (const ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("[nav] gps_gate"), std::string::npos) << e.what();
    }
    try {
        nav::load_nav_config(parse_toml_string("[nav]\nmax_speed_mps = 500.0\n"));
        ADD_FAILURE() << "out-of-range value accepted";
    } catch (const ConfigError &e) {
        EXPECT_NE(std::string(e.what()).find("max_speed_mps"), std::string::npos) << e.what();
    }
    EXPECT_THROW(nav::load_nav_config(parse_toml_string("[origin]\nlat_deg = 91\n")), ConfigError);
    // AND other daemons' tables are ignored
    EXPECT_NO_THROW(nav::load_nav_config(parse_toml_string("[map]\nwhatever = 1\n")));
}

} // namespace
} // namespace cov::test
