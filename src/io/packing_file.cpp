#include "io/packing_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "core/units.hpp"

namespace rockdem {

void write_packing(const std::string& path, const Packing& p, const std::string& comment) {
  // Written beside it and renamed at the end, so that a full disk or a crash
  // never leaves half a packing where a whole one was.
  const std::string tmp = path + ".tmp";
  const auto fail = [&](const char* what) {
    const int err = errno;  // why, before remove() may set another
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(fmt::format("{} packing file '{}': {}", what, path, std::strerror(err)));
  };
  errno = 0;
  std::ofstream out(tmp);
  if (!out) fail("cannot write");
  out << "# rockdem packing: x y z r [m]\n";
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  }
  if (p.shape.is_cylinder())
    out << fmt::format("# shape cylinder {:.17g} {:.17g}\n", p.shape.wx, p.shape.height);
  else
    out << fmt::format("# shape prism {:.17g} {:.17g} {:.17g}\n", p.shape.wx, p.shape.wy,
                       p.shape.height);
  for (std::size_t i = 0; i < p.size(); ++i)
    out << fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", p.pos[i].x, p.pos[i].y, p.pos[i].z,
                       p.radius[i]);
  out.close();
  if (!out) fail("error while writing");
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail("cannot write");
}

namespace {
bool parse_shape(const std::string& line, SpecimenShape& shape) {
  std::istringstream in(line.substr(1));
  std::string word, kind;
  if (!(in >> word) || word != "shape" || !(in >> kind)) return false;
  if (kind == "prism") {
    double a, b, h;
    if (in >> a >> b >> h && a > 0 && b > 0 && h > 0) {
      shape = SpecimenShape::prism(a, b, h);
      return true;
    }
  } else if (kind == "cylinder") {
    double d, h;
    if (in >> d >> h && d > 0 && h > 0) {
      shape = SpecimenShape::cylinder(d, h);
      return true;
    }
  }
  return false;
}
}  // namespace

namespace {

// A '# shape' header may differ from the spheres' extent by this fraction
// (spheres a little inside the box, or pressing into its walls).
constexpr double kShapeTolerance = 0.05;

// Least part of its bounding box a packing's spheres fill (a loose random
// packing fills about 55 %).
constexpr double kMinSolidFraction = 0.10;

// Spheres far outside the bulk of the packing (a stray line, a unit slip)
// would set the specimen's outline and ruin every measurement: refused by
// line. The bulk is the 1st to 99th percentile of the centres on each axis;
// a sphere more than 20 % of that span (plus its diameter) outside it is
// an outlier. Small packings (under 100 spheres) are taken as they are.
void reject_outliers(const std::string& path, const Packing& p,
                     const std::vector<std::size_t>& line_of) {
  const std::size_t n = p.size();
  if (n < 100) return;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c(n);
    for (std::size_t i = 0; i < n; ++i) c[i] = p.pos[i][a];
    std::vector<double> sorted = c;
    const std::size_t k1 = n / 100, k99 = n - 1 - n / 100;
    std::nth_element(sorted.begin(), sorted.begin() + k1, sorted.end());
    const double q1 = sorted[k1];
    std::nth_element(sorted.begin(), sorted.begin() + k99, sorted.end());
    const double q99 = sorted[k99];
    const double margin = 0.2 * (q99 - q1);
    std::vector<std::size_t> bad;
    for (std::size_t i = 0; i < n; ++i)
      if (c[i] < q1 - margin - 2 * p.radius[i] || c[i] > q99 + margin + 2 * p.radius[i])
        bad.push_back(i);
    if (bad.empty()) continue;
    std::vector<std::string> where;
    for (std::size_t b = 0; b < std::min<std::size_t>(bad.size(), 5); ++b)
      where.push_back(fmt::format("line {} ({:g}, {:g}, {:g})", line_of[bad[b]], p.pos[bad[b]].x,
                                  p.pos[bad[b]].y, p.pos[bad[b]].z));
    throw Error(fmt::format(
        "packing file '{}': {} sphere(s) lie far outside the bulk of the specimen ({} from "
        "{:.6g} to {:.6g} m): {}{}; remove them",
        path, bad.size(), "xyz"[a], q1, q99, fmt::join(where, ", "),
        bad.size() > 5 ? ", ..." : ""));
  }
}

}  // namespace

std::size_t count_packing_spheres(const std::string& path) {
  std::ifstream in(path);
  std::size_t count = 0;
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#') ++count;
  }
  return count;
}

Packing read_packing(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw Error(fmt::format("cannot open packing file '{}': {}", path, std::strerror(errno)));
  Packing p;
  std::vector<std::size_t> line_of;  // of each sphere, for messages
  bool has_shape = false;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    if (line[first] == '#') {
      if (parse_shape(line.substr(first), p.shape)) has_shape = true;
      continue;
    }
    std::istringstream fields(line);
    double v[4];
    std::string extra;
    std::size_t got = 0;
    for (std::string token; got < 5 && fields >> token; ++got) {
      if (got == 4) {
        extra = token;
        break;
      }
      std::size_t used = 0;
      try {
        v[got] = std::stod(token, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != token.size())
        throw Error(
            fmt::format("{}:{}: '{}' is not a number (expected x y z r)", path, number, token));
    }
    if (got != 4 || !extra.empty())
      throw Error(fmt::format("{}:{}: expected 4 numbers (x y z r), found '{}'", path, number,
                              line.substr(first)));
    for (double x : v)
      if (!std::isfinite(x))
        throw Error(
            fmt::format("{}:{}: non-finite value in '{}'", path, number, line.substr(first)));
    if (v[3] <= 0.0)
      throw Error(fmt::format("{}:{}: radius {} must be positive", path, number, v[3]));
    p.pos.push_back({v[0], v[1], v[2]});
    p.radius.push_back(v[3]);
    line_of.push_back(number);
  }
  if (p.size() == 0) throw Error(fmt::format("packing file '{}' holds no spheres", path));
  reject_outliers(path, p, line_of);
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi{-lo.x, -lo.y, -lo.z};
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p.pos[i][a] - p.radius[i]);
      hi[a] = std::max(hi[a], p.pos[i][a] + p.radius[i]);
    }
  // Spheres that fill a small part of their bounding box are no packing
  // (a unit slip, a sphere misplaced among few): every test would measure
  // empty space, and sampling it would take forever.
  double solid = 0.0;
  for (const double r : p.radius) solid += 4.0 / 3.0 * kPi * r * r * r;
  const double box = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  if (solid < kMinSolidFraction * box)
    throw Error(fmt::format(
        "packing file '{}': its {} spheres fill {:.3g} % of their bounding box {:.6g} x {:.6g} x "
        "{:.6g} m (a packing fills 50-65 %): a coordinate in other units, or spheres misplaced?",
        path, p.size(), 100.0 * solid / box, hi.x - lo.x, hi.y - lo.y, hi.z - lo.z));
  if (has_shape) {
    // The header must describe the spheres that follow it.
    const double want[3] = {p.shape.wx, p.shape.wy, p.shape.height};
    for (int a = 0; a < 3; ++a)
      if (std::abs((hi[a] - lo[a]) / want[a] - 1.0) > kShapeTolerance)
        throw Error(fmt::format(
            "packing file '{}': its '# shape' header says {} but the spheres span {:.6g} x "
            "{:.6g} x {:.6g} m; correct or remove the header",
            path, p.shape.describe(), hi.x - lo.x, hi.y - lo.y, hi.z - lo.z));
  } else {
    for (Vec3& x : p.pos) x -= lo;
    p.shape = SpecimenShape::prism(hi.x - lo.x, hi.y - lo.y, hi.z - lo.z);
  }
  return p;
}

}  // namespace rockdem
