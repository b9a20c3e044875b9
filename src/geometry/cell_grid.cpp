#include "geometry/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockdem {

void CellGrid::build(std::span<const Vec3> pos, double min_cell_size) {
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi{-lo.x, -lo.y, -lo.z};
  for (const Vec3& p : pos) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  if (pos.empty()) lo = hi = Vec3{};
  lo_ = lo;
  h_ = min_cell_size;
  // Fragments flying apart after failure must not blow the grid up: cap the
  // cell count at a few per particle by widening the cells.
  const double max_cells = 8.0 * static_cast<double>(std::max<std::size_t>(pos.size(), 1)) + 27.0;
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) {
      dims_[a] = static_cast<int>(std::floor((hi[a] - lo[a]) / h_)) + 1;
      cells *= dims_[a];
    }
    if (cells <= max_cells) break;
    h_ *= 1.5;
  }

  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  std::vector<std::uint32_t> cell(pos.size());
  start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const auto c = cell_of(pos[i]);
    cell[i] = static_cast<std::uint32_t>(linear(c[0], c[1], c[2]));
    ++start_[cell[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  members_.resize(pos.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < pos.size(); ++i)
    members_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
}

std::array<int, 3> CellGrid::cell_of(const Vec3& x) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) {
    const int k = static_cast<int>(std::floor((x[a] - lo_[a]) / h_));
    c[a] = std::clamp(k, 0, dims_[a] - 1);
  }
  return c;
}

namespace {
bool within(const Vec3& a, const Vec3& b, double ra, double rb, double gamma, double gap) {
  const double reach = gamma * (ra + rb) + gap;
  return norm2(b - a) <= reach * reach;
}
}  // namespace

PairList find_pairs(std::span<const Vec3> pos, std::span<const double> radius, double gamma,
                    double gap) {
  const std::size_t n = pos.size();
  if (n == 0) return {};
  const double rmax = *std::max_element(radius.begin(), radius.end());
  CellGrid grid;
  grid.build(pos, 2.0 * gamma * rmax + gap);

  // One pass: each chunk of particles collects its pairs in its own list,
  // and the lists are joined in chunk order, so the result is laid out in
  // particle order without locks. (A count pass and a fill pass did the
  // search twice; the price is the pairs held twice while they are joined.)
  constexpr std::size_t kChunk = 256;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<PairList> found(chunks);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    PairList& out = found[c];
    for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
      const std::size_t first = out.size();
      grid.for_each_near(pos[i], [&](std::uint32_t j) {
        if (j > i && within(pos[i], pos[j], radius[i], radius[j], gamma, gap))
          out.emplace_back(static_cast<std::uint32_t>(i), j);
      });
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
    }
  }
  std::size_t total = 0;
  for (const PairList& f : found) total += f.size();
  PairList pairs;
  pairs.reserve(total);
  for (PairList& f : found) {
    pairs.insert(pairs.end(), f.begin(), f.end());
    PairList().swap(f);
  }
  return pairs;
}

PairList find_pairs_brute_force(std::span<const Vec3> pos, std::span<const double> radius,
                                double gamma, double gap) {
  PairList pairs;
  for (std::size_t i = 0; i < pos.size(); ++i)
    for (std::size_t j = i + 1; j < pos.size(); ++j)
      if (within(pos[i], pos[j], radius[i], radius[j], gamma, gap))
        pairs.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  return pairs;
}

}  // namespace rockdem
