// The adaptive loading rate: fast while the specimen is elastic, slow while
// its bonds break. A lab test's answer is quasi-static when the specimen is
// in equilibrium at every moment of the loading; what takes it out of
// equilibrium is the breaking of bonds, whose released force needs time
// (wave transits) to redistribute before the loading should go on. While no
// bond breaks, a faster loading changes nothing but a small inertial lag;
// while bonds break at a steady rate per unit of strain (diffuse damage) a
// moderate rate is enough; when they break in a burst (a crack cascade, the
// peak) the loading must all but wait for it.
//
// So the rate follows the damage: at every record the factor on the test's
// quasi-static base rate is the target damage per unit of strain over the
// damage per unit of strain just measured (the broken fraction of the
// initial bonds per axial strain), clamped to [slowest, fastest]; it falls
// at once and rises by at most `rise` per record (the walls are not jolted).
// The measured damage per strain is the larger of the last record's and the
// mean of the last `window` records': a burst is seen at its first record,
// the noise of a few cracks per record is averaged out.
//
// An option for brittle specimens (`transit_strain_fraction`, off by
// default): once a bond has broken, a cascade can start at any record, and
// the loading goes on while it runs. The stress it overshoots by is about E
// times the strain loaded in the cascade's few wave transits; relative to
// the peak (about E times the peak strain) that is the strain per transit
// over the peak strain. So from the first broken bond on, the strain loaded
// per P-wave transit is held to `transit_strain_fraction` of the axial
// strain reached (below the peak strain before the peak). A specimen that
// fails at a small strain (γint = 1, N 5: 0.05 % in compression against the
// granite's 0.3 %) is then loaded slowly near its peak although few bonds
// break before it (docs/loading_rate.md).
//
// The controller only sees crack counts and strains, which are the same for
// any thread count: the run stays bit-identical across threads.
#pragma once

#include <cstddef>
#include <vector>

#include "core/serialize.hpp"

namespace rockdem {

struct LoadingRateOptions {
  bool adaptive = true;
  double fastest = 4.0;   // factor on the base rate while no bond breaks
  double slowest = 0.25;  // ... in a crack burst
  double rise = 1.25;     // the largest increase of the factor per record
  // Target damage per unit of axial strain: at this many broken bonds per
  // bond per unit strain the test runs at its base rate.
  double damage_per_strain = 600.0;
  std::size_t window = 4;  // records averaged
  // Once a bond broke: the strain loaded per P-wave transit at most this
  // fraction of the axial strain reached (0: no such bound, the default).
  double transit_strain_fraction = 0.0;
};

class LoadingRate {
 public:
  LoadingRate() = default;
  LoadingRate(const LoadingRateOptions& options, std::size_t bonds)
      : o_(options), bonds_(bonds), factor_(options.adaptive ? options.fastest : 1.0) {}

  // The factor to load with next, given the bonds that broke over the last
  // record interval, the axial strain it covered, the axial strain reached
  // and the strain the base rate (factor 1) loads per P-wave transit.
  double update(std::size_t new_cracks, double strain, double axial_strain,
                double base_strain_per_transit);
  double factor() const { return factor_; }

  // The state; the options are the run's (load() expects the same ones).
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  LoadingRateOptions o_;
  std::size_t bonds_ = 0;
  double factor_ = 1.0;
  bool broken_ = false;                  // a bond has broken
  std::vector<double> damage_, strain_;  // of the last `window` records, oldest first
};

}  // namespace rockdem
