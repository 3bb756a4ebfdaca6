// map_sink.hpp - where MapCore's outputs go: the receiver the caller passes
// into each input call (core_status.hpp, "Output"), called before it returns.
#ifndef COV_COVMAP_MAP_SINK_HPP
#define COV_COVMAP_MAP_SINK_HPP

#include <utility>
#include <vector>

#include "cov/coverage_status_t.hpp"
#include "cov/coverage_tile_t.hpp"

namespace cov {

/** Receiver of MapCore's outputs; the defaults drop them. */
class MapSink {
  public:
    virtual ~MapSink() = default;
    /// one tile of a publication, in batch order; the publication's
    /// COVERAGE_STATUS follows its tiles
    virtual void on_tile(const coverage_tile_t &) {}
    virtual void on_status(const coverage_status_t &) {}
    /// the base changed (a window was folded): a checkpoint is due now
    virtual void on_checkpoint_due() {}
};

/** A sink that gathers the outputs of one or more calls for the caller to
 *  handle afterwards (e.g. a checkpoint before the publication is sent). */
class MapCollector : public MapSink {
  public:
    struct Output {
        std::vector<coverage_tile_t> tiles; ///< every tile since the last take()
        bool has_status = false;
        coverage_status_t status; ///< the latest one
        bool checkpoint_due = false;
    };
    void on_tile(const coverage_tile_t &t) override { out_.tiles.push_back(t); }
    void on_status(const coverage_status_t &s) override {
        out_.status = s;
        out_.has_status = true;
    }
    void on_checkpoint_due() override { out_.checkpoint_due = true; }
    /// everything gathered since the last take()
    Output take() {
        Output o = std::move(out_);
        out_ = Output();
        return o;
    }

  private:
    Output out_;
};

} // namespace cov

#endif // COV_COVMAP_MAP_SINK_HPP
