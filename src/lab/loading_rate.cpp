#include "lab/loading_rate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rockdem {

double LoadingRate::update(std::size_t new_cracks, double strain, double axial_strain,
                           double base_strain_per_transit) {
  if (!o_.adaptive || bonds_ == 0 || !(strain > 0.0)) return factor_;
  broken_ = broken_ || new_cracks > 0;
  const double damage = static_cast<double>(new_cracks) / static_cast<double>(bonds_);
  damage_.push_back(damage);
  strain_.push_back(strain);
  if (damage_.size() > o_.window) {
    damage_.erase(damage_.begin());
    strain_.erase(strain_.begin());
  }
  const double mean = std::accumulate(damage_.begin(), damage_.end(), 0.0) /
                      std::accumulate(strain_.begin(), strain_.end(), 0.0);
  const double per_strain = std::max(damage / strain, mean);
  double wanted = per_strain > 0.0 ? o_.damage_per_strain / per_strain : o_.fastest;
  if (broken_ && o_.transit_strain_fraction > 0.0 && base_strain_per_transit > 0.0)
    wanted = std::min(
        wanted, o_.transit_strain_fraction * std::abs(axial_strain) / base_strain_per_transit);
  factor_ = std::clamp(std::min(wanted, o_.rise * factor_), o_.slowest, o_.fastest);
  return factor_;
}

void LoadingRate::save(ArchiveWriter& a) const {
  a.put(bonds_);
  a.put(factor_);
  a.put(broken_);
  a.put(damage_);
  a.put(strain_);
}

void LoadingRate::load(ArchiveReader& a) {
  a.get(bonds_);
  a.get(factor_);
  a.get(broken_);
  a.get(damage_);
  a.get(strain_);
}

}  // namespace rockdem
