// nav_shell.hpp - covnav's LCM adapter: one handler per input channel
// (decode, hand to the core, count), one publish per output (NAV,
// NAV_TRAJECTORY, NAV_STATUS). Used by main.cpp and by tests over memq://.
#ifndef COV_NAV_NAV_SHELL_HPP
#define COV_NAV_NAV_SHELL_HPP

#include <lcm/lcm-cpp.hpp>
#include <string>

#include <cov/nav_status_t.hpp>
#include <cov/nav_t.hpp>
#include <cov/nav_trajectory_t.hpp>

#include "cov/common/daemon.hpp"
#include "covnav/nav_core.hpp"

namespace cov::nav {

struct NavChannels {
    std::string dvl = "DVL", heading = "HEADING", gps = "GPS", vehicle = "VEHICLE";
    std::string depth = "DEPTH";
    std::string nav = "NAV", trajectory = "NAV_TRAJECTORY", status = "NAV_STATUS";
};

class NavShell : public NavSink {
  public:
    /** Subscribes on `lcm` (not owned; must outlive the shell). Throws on bad params. */
    NavShell(lcm::LCM *lcm, const NavParams &p, const GeoOrigin &origin, const NavChannels &ch);
    ~NavShell() override;
    NavShell(const NavShell &) = delete;
    NavShell &operator=(const NavShell &) = delete;

    void publish_status();
    const NavCore &core() const { return core_; }
    int64_t decode_errors() const { return decode_errors_; }

    void on_nav(const NavEstimate &e) override;
    void on_trajectory(const Trajectory &t) override;
    void on_fix(const GpsSample &g, const GpsResult &r) override;

  private:
    void on_dvl(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_heading(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_gps(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_vehicle(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_depth(const lcm::ReceiveBuffer *rb, const std::string &ch);

    lcm::LCM *lcm_;
    NavCore core_;
    NavChannels ch_;
    lcm::Subscription *subs_[5] = {nullptr, nullptr, nullptr, nullptr, nullptr};
    int64_t decode_errors_ = 0;
    RateLimitedLog log_;
};

} // namespace cov::nav

#endif // COV_NAV_NAV_SHELL_HPP
