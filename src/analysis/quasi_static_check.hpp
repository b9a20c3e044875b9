// Whether a test was loaded slowly enough for its peak to be a
// quasi-static strength: the loading rate at the peak record (the base rate
// times that record's rate_factor) against the test's quasi-static default
// on the same specimen (LabResult::quasi_static_rate, a strain of 2e-6 in
// tension or 4e-6 in compression per P-wave transit).
//
// How far above the default a peak holds (docs/loading_rate.md, the
// granite on 2 000 spheres, three seeds, constant rates against half the
// base): the tension peak rises smoothly with the rate, +0.3 % at the base
// rate, +1.7 % at 4 x, +7.6 % at 64 x; one UCS peak scatters by +-10 %
// from seed to seed and their mean shows no rise up to 32 x, +18 % at 64 x
// and +40 % at 128 x. Beyond the limits below, the stress a released
// bond's force passes on is carried by the specimen's inertia, the peak is
// a dynamic strength, and the run says so. The check is one-sided: below
// the limits a peak is not proven quasi-static (brittle specimens of
// gamma_int = 1 come out up to 2 % high at the adaptive default).
#pragma once

#include <string>

#include "analysis/curve_analysis.hpp"
#include "lab/lab_run.hpp"

namespace rockdem {

// The rate at the peak, over the quasi-static default, up to which a
// test's peak was checked quasi-static: 2 in tension (within 1 % of half
// the base rate); 4 in compression, the adaptive rate's fastest factor, at
// which the granite's default UCS and triaxial peaks agree with the
// constant base rate's.
double quasi_static_rate_limit(const std::string& test);

// The loading rate at the peak over the quasi-static default; NaN without
// records or without a default rate.
double rate_at_peak_over_quasi_static(const LabResult& r, const CurveAnalysis& a);

// What the run says when that factor exceeds the test's limit; empty
// otherwise.
std::string loading_rate_warning(const LabResult& r, const CurveAnalysis& a,
                                 const std::string& test);

}  // namespace rockdem
