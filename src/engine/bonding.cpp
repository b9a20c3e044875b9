#include "engine/bonding.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "geometry/cell_grid.hpp"

namespace rockdem {

std::size_t create_bonds(const ParticleStore& p, InteractionStore& pairs, double gamma) {
  const PairList bonded = find_pairs(p.pos, p.radius, gamma, 0.0);
  pairs.clear();
  pairs.reserve(bonded.size());
  for (const auto& [a, b] : bonded) {
    PairState s;
    s.kind = InteractionKind::kBond;
    s.d_eq = norm(p.pos[b] - p.pos[a]);
    pairs.push(a, b, s);
  }
  pairs.build_adjacency(p.size());
  return bonded.size();
}

double coordination_number(std::size_t bonds, std::size_t particles) {
  return particles == 0 ? 0.0 : 2.0 * static_cast<double>(bonds) / static_cast<double>(particles);
}

double coordination_for_gamma(const ParticleStore& p, double gamma) {
  return coordination_number(find_pairs(p.pos, p.radius, gamma, 0.0).size(), p.size());
}

GammaChoice gamma_for_coordination(const ParticleStore& p, double target, double gamma_max) {
  if (p.empty()) throw Error("cannot choose gamma_int for an empty specimen");
  const PairList near = find_pairs(p.pos, p.radius, gamma_max, 0.0);
  std::vector<double> ratio(near.size());
  for (std::size_t k = 0; k < near.size(); ++k) {
    const auto [a, b] = near[k];
    ratio[k] = norm(p.pos[b] - p.pos[a]) / (p.radius[a] + p.radius[b]);
  }
  std::sort(ratio.begin(), ratio.end());
  const auto n = static_cast<double>(p.size());
  const auto wanted = static_cast<std::size_t>(std::llround(0.5 * target * n));
  const auto at_one =
      static_cast<std::size_t>(std::upper_bound(ratio.begin(), ratio.end(), 1.0) - ratio.begin());
  if (wanted < at_one)
    throw Error(fmt::format(
        "coordination number {} is below what gamma_int = 1 already gives on this packing ({:.2f})",
        target, coordination_number(at_one, p.size())));
  if (wanted > ratio.size())
    throw Error(fmt::format("coordination number {} needs gamma_int above {} on this packing",
                            target, gamma_max));
  if (wanted == at_one) return {1.0, coordination_number(at_one, p.size())};
  const double last = ratio[wanted - 1];
  const double next = wanted < ratio.size() ? ratio[wanted] : gamma_max;
  return {0.5 * (last + next), coordination_number(wanted, p.size())};
}

double coordination_for_gamma(const ParticleStore& p, double gamma,
                              const std::vector<char>& counted) {
  std::size_t n = 0, ends = 0;
  for (const char c : counted) n += c ? 1 : 0;
  if (n == 0) return 0.0;
  for (const auto& [a, b] : find_pairs(p.pos, p.radius, gamma, 0.0))
    ends += (counted[a] ? 1 : 0) + (counted[b] ? 1 : 0);
  return static_cast<double>(ends) / static_cast<double>(n);
}

GammaChoice gamma_for_coordination(const ParticleStore& p, double target,
                                   const std::vector<char>& counted, double gamma_max) {
  if (counted.size() != p.size()) throw Error("the counted particles do not match the packing");
  std::size_t n = 0;
  for (const char c : counted) n += c ? 1 : 0;
  if (n == 0) throw Error("cannot choose gamma_int: no particle to count the coordination over");
  // Each candidate pair with the number of its ends that count; pairs of two
  // uncounted particles do not change N and are left out.
  std::vector<std::pair<double, int>> pairs;
  for (const auto& [a, b] : find_pairs(p.pos, p.radius, gamma_max, 0.0)) {
    const int ends = (counted[a] ? 1 : 0) + (counted[b] ? 1 : 0);
    if (ends > 0) pairs.emplace_back(norm(p.pos[b] - p.pos[a]) / (p.radius[a] + p.radius[b]), ends);
  }
  std::sort(pairs.begin(), pairs.end());
  const double wanted = target * static_cast<double>(n);  // bond ends
  std::size_t k = 0;                                      // the first k pairs are bonded ...
  double have = 0.0;                                      // ... and give this many ends
  while (k < pairs.size() && have < wanted) have += pairs[k++].second;
  if (have < wanted)
    throw Error(fmt::format("coordination number {} needs gamma_int above {} on this packing",
                            target, gamma_max));
  if (k > 0 && have - wanted > wanted - (have - pairs[k - 1].second))  // one pair fewer is closer
    have -= pairs[--k].second;
  const auto at_one = static_cast<std::size_t>(
      std::upper_bound(pairs.begin(), pairs.end(), std::pair{1.0, 2}) - pairs.begin());
  const double n_counted = static_cast<double>(n);
  if (k < at_one)
    throw Error(fmt::format(
        "coordination number {} is below what gamma_int = 1 already gives on this packing ({:.2f})",
        target, coordination_for_gamma(p, 1.0, counted)));
  if (k == at_one) return {1.0, have / n_counted};
  const double next = k < pairs.size() ? pairs[k].first : gamma_max;
  return {0.5 * (pairs[k - 1].first + next), have / n_counted};
}

double gamma_limit(double rmin, double rmax) {
  return 1.0 + rmin / rmax;
}

}  // namespace rockdem
