#include "geometry/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/simd.hpp"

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
// Whether spheres a and b are within the search distance; T is double (a
// bool) or a SIMD pack of candidates (a mask): one formula for the grid's
// packed search and the brute-force reference.
template <class T>
ROCKDEM_INLINE auto within(const Vec3T<T>& a, const Vec3T<T>& b, const T& ra, const T& rb,
                           double gamma, double gap) {
  const T reach = gamma * (ra + rb) + gap;
  return norm2(b - a) <= reach * reach;
}
}  // namespace

// GCC 12 reports a false -Wmaybe-uninitialized inside its own conversion
// intrinsic (the undefined pass-through of the masked builtin) here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// The grid's candidates of each particle are tested a SIMD pack at a time
// from copies of the positions and radii in the grid's member order (a row of
// three cells is one contiguous run: loads, not gathers), by within()
// itself, so the pairs are the brute-force search's.
PairList find_pairs(std::span<const Vec3> pos, std::span<const double> radius, double gamma,
                    double gap) {
  const std::size_t n = pos.size();
  if (n == 0) return {};
  const double rmax = *std::max_element(radius.begin(), radius.end());
  CellGrid grid;
  grid.build(pos, 2.0 * gamma * rmax + gap);
  // Padded by a pack: a run's last pack reads past its end (those lanes are
  // masked off).
  std::vector<std::uint32_t> mj(grid.members().begin(), grid.members().end());
  mj.resize(n + kPackWidth, 0);
  std::vector<double> mx(n + kPackWidth, 0.0), my(n + kPackWidth, 0.0), mz(n + kPackWidth, 0.0),
      mr(n + kPackWidth, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t j = mj[k];
    mx[k] = pos[j].x;
    my[k] = pos[j].y;
    mz[k] = pos[j].z;
    mr[k] = radius[j];
  }
  const Pack lane([](auto l) { return static_cast<double>(l); });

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
    std::vector<std::uint32_t> partners;  // of particle i, j > i
    const double *px = mx.data(), *py = my.data(), *pz = mz.data(), *pr = mr.data();
    const std::uint32_t* pj = mj.data();
    for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
      partners.clear();
      const Vec3T<Pack> xi{Pack(pos[i].x), Pack(pos[i].y), Pack(pos[i].z)};
      const Pack ri(radius[i]), self(static_cast<double>(i));
      grid.for_each_near_run(pos[i], [&](std::uint32_t begin, std::uint32_t end) {
        const double last = end;
        for (std::uint32_t k = begin; k < end; k += kPackWidth) {
          const Vec3T<Pack> xj{Pack(px + k, stdx::element_aligned),
                               Pack(py + k, stdx::element_aligned),
                               Pack(pz + k, stdx::element_aligned)};
          const Pack rj(pr + k, stdx::element_aligned);
          const auto near = within<Pack>(xi, xj, ri, rj, gamma, gap) &&
                            (lane + static_cast<double>(k) < last) &&
                            (uint32s_to_pack(pj + k) > self);
          if (stdx::none_of(near)) continue;
          for (std::size_t l = 0; l < kPackWidth; ++l)
            if (near[l]) partners.push_back(pj[k + l]);
        }
      });
      std::sort(partners.begin(), partners.end());
      for (std::uint32_t j : partners) out.emplace_back(static_cast<std::uint32_t>(i), j);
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
#pragma GCC diagnostic pop

PairList find_pairs_brute_force(std::span<const Vec3> pos, std::span<const double> radius,
                                double gamma, double gap) {
  PairList pairs;
  for (std::size_t i = 0; i < pos.size(); ++i)
    for (std::size_t j = i + 1; j < pos.size(); ++j)
      if (within<double>(pos[i], pos[j], radius[i], radius[j], gamma, gap))
        pairs.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  return pairs;
}

}  // namespace rockdem
