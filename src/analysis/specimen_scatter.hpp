// The scatter of a failure envelope between specimens. One specimen's peak
// in this model is chaotic (a local failure runs away or is arrested: up to
// ±15 % between packings at 4 000 spheres, docs/calibration_benchmark.md),
// so a lab's practice holds here too: several specimens per confinement
// (ISRM: at least five for the UCS), the envelope fitted through all of
// them, and its spread told by fitting each specimen's series alone.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "analysis/envelope_fits.hpp"

namespace rockdem {

// Mean and sample standard deviation (n - 1) of n values; sd is NaN below 2.
struct Spread {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
};
Spread spread_of(const std::vector<double>& values);

// A peak of one specimen: the packing seed it was made with.
struct SpecimenPeak {
  std::uint64_t seed = 0;
  StrengthPoint point;
};

// The envelope of one specimen's peaks alone (one that is none, too few
// peaks among them, is left out of the spreads).
struct SpecimenEnvelope {
  std::uint64_t seed = 0;
  HoekBrown hoek_brown;
  MohrCoulomb mohr_coulomb;
};

// The peaks at one confinement over the specimens.
struct ConfinementSpread {
  double sigma3 = 0.0;
  Spread sigma1;
};

struct EnvelopeScatter {
  std::vector<SpecimenEnvelope> specimens;  // in the order the seeds first appear
  // Over the specimens whose fit is an envelope (envelope_problem empty).
  Spread hb_sigma_c, hb_m, hb_s;
  Spread mc_cohesion, mc_friction_angle;  // [Pa], [rad]
  std::vector<ConfinementSpread> peaks;   // in the order the confinements first appear
};

// Each seed's series fitted as fit_envelope fits the whole one (Hoek-Brown
// with s = 1, or (m, s) for a given sigma_c > 0; Mohr-Coulomb), then the
// spreads of the fitted parameters and of the peaks at each confinement.
EnvelopeScatter envelope_scatter(const std::vector<SpecimenPeak>& peaks,
                                 double hoek_brown_sigma_c = 0.0);

}  // namespace rockdem
