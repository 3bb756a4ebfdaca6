// drift_model.hpp - where the vehicle will really fly a commanded leg: the
// drift feed-forward (an addition to the paper).
//
// Without observations the predicted cross-track std at distance s along a
// leg is the dead-reckoning model sigma(s) = sqrt(sigma0^2 + (growth * s)^2)
// (the helm follows its own estimate, so this is where the vehicle may really
// go). After each track the smoothed trajectory tells where the vehicle went
// relative to the commanded line. A compass bias makes that offset repeat,
// track after track, for the same direction of travel, so the model predicts
// the next pass at d + e(s) (e the mean observed offset profile for that
// direction, in `bands` along-track bands) with the observed track-to-track
// variability as its uncertainty.
//
// Bands are indexed by the distance flown from the leg's own start (band b
// covers [b, b+1) * full_length / kBands): the vehicle starts every leg after
// a surfacing with GPS (covsim's helm: surfaced at the end of a track, surface
// transit to the next start), so a partial leg starts with sigma0 again and
// uses the first bands of the profile. Distance flown, not northing, is what
// a compass bias or a current turns into cross-track offset.
#ifndef COV_COVPLAN_DRIFT_MODEL_HPP
#define COV_COVPLAN_DRIFT_MODEL_HPP

#include <vector>

#include "leg_geometry.hpp"
#include "libcov/cov.h"

namespace cov {

class DriftModel {
  public:
    static constexpr int kBands = 8;

    /// sigma0_m, growth (m/m) >= 0; reach_m: the curve's reach (samples farther
    /// than 3 reaches from the commanded line are not on that track).
    DriftModel(const LegGeometry &legs, double sigma0_m, double growth, double reach_m);

    /// The dead-reckoning cross-track std at distance s along a leg (m).
    double sigma_at(double s_m) const;
    /// Predicted mean offset and std (m) of the actual path from the commanded
    /// line, for a direction, at along-track band b (0..kBands-1).
    double offset_m(bool north, int band) const;
    double sigma_m(bool north, int band) const;
    /// The band of a point s_m along a leg from its start (clamped to 0..kBands-1).
    int band_at(double s_m) const;
    /// Fold the smoothed samples of the track just flown (commanded at
    /// offset_m over span, heading north or south) into that direction's
    /// profile; samples outside span are not on the leg.
    void observe(const std::vector<cov_pose_sample_t> &smoothed, double offset_m, bool north,
                 const LegSpan &span);
    /// The same for a full leg.
    void observe(const std::vector<cov_pose_sample_t> &smoothed, double offset_m, bool north) {
        observe(smoothed, offset_m, north, legs_.full_span());
    }

  private:
    struct Profile {
        int n = 0;
        std::vector<double> mean, var;
    };
    void fold(Profile *p, const std::vector<double> &sum, const std::vector<double> &cnt);

    LegGeometry legs_;
    double sigma0_m_, growth_, reach_m_;
    Profile dir_[2]; ///< 0 north, 1 south
};

} // namespace cov

#endif // COV_COVPLAN_DRIFT_MODEL_HPP
