// map_shell.hpp - the covmap LCM shell: subscribe, decode, feed the core,
// publish its outputs, write checkpoints. Used by the covmap daemon and by the
// tests over memq://.
#ifndef COV_COVMAP_MAP_SHELL_HPP
#define COV_COVMAP_MAP_SHELL_HPP

#include <memory>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "map_config.hpp"
#include "map_core.hpp"

namespace cov {

struct MapChannels {
    std::string nav = "NAV";
    std::string sonar = "SONAR";
    std::string vehicle = "VEHICLE";
    std::string trajectory = "NAV_TRAJECTORY";
    std::string tile = "COVERAGE_TILE";
    std::string status = "COVERAGE_STATUS";
    std::string resync = "COVERAGE_RESYNC";  ///< coverage_resync_t: republish the named tiles
                                             ///< (anything else: dropped and counted)
    std::string heartbeat = "COVMAP_STATUS"; ///< 1 Hz wall-clock copy of the status (not logged
                                             ///< into the deterministic channels)
};

class MapShell {
  public:
    /// lcm must outlive the shell. checkpoint_path empty: no checkpoints.
    MapShell(lcm::LCM *lcm, std::unique_ptr<MapCore> core, MapChannels ch,
             std::string checkpoint_path);
    ~MapShell();
    /// Handle the core's outputs gathered since the last call: write a
    /// checkpoint if one is due, publish tiles and status. Called after every
    /// input message.
    void flush();
    /// Publish the whole current state now (e.g. at shutdown) and flush.
    void publish_now();
    MapCore &core() { return *core_; }
    /// Publish the latest COVERAGE_STATUS, counters refreshed, on the heartbeat
    /// channel (called at 1 Hz of wall-clock time by the daemon).
    void heartbeat();
    int64_t decode_failures() const { return decode_failures_; }

  private:
    void on_nav(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_sonar(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_vehicle(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_trajectory(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void on_resync(const lcm::ReceiveBuffer *rb, const std::string &ch);
    void bad_message(const std::string &ch, const char *type);
    void refused(const std::string &ch, int64_t utime, const Input &verdict);

    lcm::LCM *lcm_;
    std::unique_ptr<MapCore> core_;
    MapChannels ch_;
    std::string checkpoint_path_;
    std::vector<lcm::Subscription *> subs_;
    int64_t decode_failures_ = 0;
    MapCollector out_; ///< the core's outputs until flush()
    coverage_status_t last_status_{};
    std::string last_refusal_; ///< latest refusal since the last status, for the heartbeat
};

} // namespace cov

#endif // COV_COVMAP_MAP_SHELL_HPP
