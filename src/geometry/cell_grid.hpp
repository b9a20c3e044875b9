// Linked-cell grid: particles binned into cubic cells at least as wide as the
// largest search distance, so that every pair closer than that distance lies
// in the same or in adjacent cells. Built with a counting sort, so the order
// of particles inside a cell (and hence every pair list built from it) is
// the same on every run.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/vec3.hpp"

namespace rockdem {

class CellGrid {
 public:
  // Bins the positions into cells of edge >= min_cell_size.
  void build(std::span<const Vec3> pos, double min_cell_size);

  // Calls visit(j) for every particle j in the 27 cells around the cell of
  // point x (j may be any particle, including the one at x).
  template <class Visit>
  void for_each_near(const Vec3& x, Visit&& visit) const {
    const std::array<int, 3> c = cell_of(x);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= dims_[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy;
        if (y < 0 || y >= dims_[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = c[0] + dx;
          if (xx < 0 || xx >= dims_[0]) continue;
          const std::size_t cell = linear(xx, y, z);
          for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) visit(members_[k]);
        }
      }
    }
  }

  // Calls visit(first, last) for the members [first, last) of the 27 cells
  // around the cell of point x, one call per row of (up to) three cells
  // along x: they are consecutive in the members' order.
  template <class Visit>
  void for_each_near_run(const Vec3& x, Visit&& visit) const {
    const std::array<int, 3> c = cell_of(x);
    const int x0 = std::max(c[0] - 1, 0), x1 = std::min(c[0] + 1, dims_[0] - 1);
    for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, dims_[2] - 1); ++z)
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
        visit(start_[linear(x0, y, z)], start_[linear(x1, y, z) + 1]);
  }
  // The particle indices grouped by cell (the order for_each_near_run's
  // ranges refer to).
  std::span<const std::uint32_t> members() const { return members_; }

  double cell_size() const { return h_; }
  std::array<int, 3> dims() const { return dims_; }

 private:
  std::array<int, 3> cell_of(const Vec3& x) const;
  std::size_t linear(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }

  Vec3 lo_{};
  double h_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::uint32_t> start_;    // cell c holds members_[start_[c] .. start_[c+1])
  std::vector<std::uint32_t> members_;  // particle indices, grouped by cell
};

using PairList = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// All pairs (i < j) with centre distance D <= gamma * (Ri + Rj) + gap,
// sorted by (i, j). Deterministic and parallel.
PairList find_pairs(std::span<const Vec3> pos, std::span<const double> radius, double gamma,
                    double gap);

// The same by testing every pair: the reference the grid is tested against.
PairList find_pairs_brute_force(std::span<const Vec3> pos, std::span<const double> radius,
                                double gamma, double gap);

}  // namespace rockdem
