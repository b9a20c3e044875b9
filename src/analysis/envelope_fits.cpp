#include "analysis/envelope_fits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512
// packet code when it inlines the small solves below.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop

#include <fmt/format.h>

#include "analysis/curve_analysis.hpp"

namespace rockdem {

double HoekBrown::sigma1(double sigma3) const {
  const double arg = m * sigma3 / sigma_c + s;
  return sigma3 + sigma_c * std::sqrt(std::max(arg, 0.0));
}

namespace {
double rms_of(const std::vector<StrengthPoint>& pts, auto model) {
  double ss = 0.0;
  for (const auto& p : pts) {
    const double r = p.sigma1 - model(p.sigma3);
    ss += r * r;
  }
  return std::sqrt(ss / static_cast<double>(pts.size()));
}

// Fewer than 2 peaks: no line and no curve through them.
std::string too_few_points(std::size_t points) {
  return fmt::format("no fit: {} point(s) with a peak, at least 2 needed", points);
}

// Peaks of several specimens at one sigma3: a strength, no envelope.
std::string one_confinement(std::size_t points) {
  return fmt::format(
      "no fit: the {} peaks are all at one confinement, peaks at 2 confinements or more needed",
      points);
}

// The distinct sigma3 of the peaks, rising (several specimens may share one).
std::vector<double> confinements_of(const std::vector<StrengthPoint>& pts) {
  std::vector<double> s3;
  s3.reserve(pts.size());
  for (const auto& p : pts) s3.push_back(p.sigma3);
  std::sort(s3.begin(), s3.end());
  s3.erase(std::unique(s3.begin(), s3.end()), s3.end());
  return s3;
}

}  // namespace

HoekBrown fit_hoek_brown(const std::vector<StrengthPoint>& pts, double known_sigma_c) {
  HoekBrown hb;
  hb.points = pts.size();
  hb.confinements = confinements_of(pts).size();
  if (hb.confinements < 2) return hb;  // no fit, envelope_problem says why
  const bool fix_s = known_sigma_c <= 0.0;
  // Start: (sigma1 - sigma3)^2 = (m sc) sigma3 + (s sc^2) is linear in sigma3.
  std::vector<double> x, y;
  for (const auto& p : pts) {
    x.push_back(p.sigma3);
    y.push_back((p.sigma1 - p.sigma3) * (p.sigma1 - p.sigma3));
  }
  const LineFit f = fit_line(x, y);
  if (fix_s) {
    // From the linearisation; when the data are nearly linear (a
    // Mohr-Coulomb-like envelope) its intercept can come out near or below
    // zero, and the lowest-confinement strength is the better start.
    const auto lowest = std::min_element(
        pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.sigma3 < b.sigma3; });
    const double from_fit = f.intercept > 0.0 ? std::sqrt(f.intercept) : 0.0;
    const double from_point = std::max(lowest->sigma1 - lowest->sigma3, 1.0);
    hb.sigma_c = from_fit > 0.25 * from_point ? from_fit : from_point;
    hb.s = 1.0;
  } else {
    hb.sigma_c = known_sigma_c;
    hb.s = std::max(f.intercept, 0.0) / (known_sigma_c * known_sigma_c);
  }
  hb.m = std::max(f.slope / hb.sigma_c, 0.0);
  // Gauss-Newton with step halving on the sigma1 residuals, in units of the
  // start sigma_c. Parameters: (sigma_c, m) or (m, s).
  const double scale = hb.sigma_c;
  Eigen::Vector2d p =
      fix_s ? Eigen::Vector2d(hb.sigma_c / scale, hb.m) : Eigen::Vector2d(hb.m, hb.s);
  auto model = [&](const Eigen::Vector2d& q, double s3) {
    const double sc = fix_s ? q(0) : 1.0, m = fix_s ? q(1) : q(0), s = fix_s ? 1.0 : q(1);
    return s3 / scale + sc * std::sqrt(std::max(m * (s3 / scale) / sc + s, 0.0));
  };
  auto sse = [&](const Eigen::Vector2d& q) {
    double e = 0.0;
    for (const auto& pt : pts) {
      const double r = pt.sigma1 / scale - model(q, pt.sigma3);
      e += r * r;
    }
    return e;
  };
  for (int it = 0; it < 200; ++it) {
    Eigen::MatrixXd J(pts.size(), 2);
    Eigen::VectorXd r(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const double f0 = model(p, pts[i].sigma3);
      r(row) = pts[i].sigma1 / scale - f0;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d q = p;
        const double h = 1e-7 * std::max(1.0, std::abs(p(k)));
        q(k) += h;
        J(row, k) = (model(q, pts[i].sigma3) - f0) / h;
      }
    }
    const Eigen::Vector2d step = (J.transpose() * J).ldlt().solve(J.transpose() * r);
    const double before = sse(p);
    Eigen::Vector2d next = p + step;
    for (int tries = 0; tries < 40 && !(sse(next) <= before && next(0) > 0); ++tries)
      next = p + std::ldexp(1.0, -tries - 1) * step;
    const bool converged = (next - p).norm() < 1e-14 * (1.0 + p.norm());
    if (sse(next) <= before) p = next;
    if (converged) break;
  }
  if (fix_s) {
    hb.sigma_c = p(0) * scale;
    hb.m = p(1);
  } else {
    hb.m = p(0);
    hb.s = p(1);
  }
  hb.rms = rms_of(pts, [&](double s3) { return hb.sigma1(s3); });
  return hb;
}

MohrCoulomb fit_mohr_coulomb(const std::vector<StrengthPoint>& pts) {
  MohrCoulomb mc;
  mc.points = pts.size();
  mc.confinements = confinements_of(pts).size();
  if (mc.confinements < 2) return mc;  // no fit, envelope_problem says why
  std::vector<double> x, y;
  for (const auto& p : pts) {
    x.push_back(p.sigma3);
    y.push_back(p.sigma1);
  }
  const LineFit f = fit_line(x, y);
  mc.intercept = f.intercept;
  mc.slope = f.slope;
  mc.rms = rms_of(pts, [&](double s3) { return mc.intercept + mc.slope * s3; });
  if (!(f.slope >= 1.0)) {
    // A slope below 1 would be a negative friction angle, below 0 not even
    // an angle (sin phi outside [-1, 1]).
    mc.friction_angle = mc.cohesion = std::numeric_limits<double>::quiet_NaN();
    return mc;
  }
  const double sin_phi = (f.slope - 1.0) / (f.slope + 1.0);
  mc.friction_angle = std::asin(sin_phi);
  mc.cohesion = f.intercept * (1.0 - sin_phi) / (2.0 * std::cos(mc.friction_angle));
  return mc;
}

std::string envelope_problem(const HoekBrown& hb) {
  if (hb.points < 2) return too_few_points(hb.points);
  if (hb.confinements == 1) return one_confinement(hb.points);
  if (hb.m >= 0.0 && hb.s >= 0.0 && hb.sigma_c > 0.0) return {};
  const char* what = hb.m < 0.0   ? "the peak deviator falls as sigma3 rises"
                     : hb.s < 0.0 ? "no strength without confinement"
                                  : "sigma_c is not positive";
  return fmt::format(
      "no failure envelope: sigma_c = {:.4g} MPa, m = {:.3g}, s = {:.3g} ({}); the peaks scatter "
      "more than the confinement strengthens them: more points or larger specimens",
      hb.sigma_c * 1e-6, hb.m, hb.s, what);
}

std::string envelope_problem(const MohrCoulomb& mc) {
  if (mc.points < 2) return too_few_points(mc.points);
  if (mc.confinements == 1) return one_confinement(mc.points);
  if (mc.slope >= 1.0) return {};
  return fmt::format(
      "no failure envelope: the peak sigma1 changes by {:.3g} per unit of sigma3, less than 1 "
      "(the friction angle would be negative); the peaks scatter more than the confinement "
      "strengthens them: more points or larger specimens",
      mc.slope);
}

BilinearEnvelope fit_bilinear(const std::vector<StrengthPoint>& pts_in) {
  BilinearEnvelope best;
  std::vector<StrengthPoint> pts = pts_in;
  std::sort(pts.begin(), pts.end(),
            [](const StrengthPoint& a, const StrengthPoint& b) { return a.sigma3 < b.sigma3; });
  const std::vector<double> s3s = confinements_of(pts);
  if (s3s.size() < 4) return best;
  double best_ss = std::numeric_limits<double>::max();
  // Candidate breaks on a fine grid between the 2nd and the 2nd-last
  // confinement: sigma1 = a + b1 s3 for s3 <= B, a + b1 B + b2 (s3 - B)
  // above, linear in (a, b1, b2) for a fixed B.
  const double lo = s3s[1], hi = s3s[s3s.size() - 2];
  for (int k = 0; k <= 400; ++k) {
    const double B = lo + (hi - lo) * k / 400.0;
    Eigen::MatrixXd X(pts.size(), 3);
    Eigen::VectorXd y(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double s3 = pts[i].sigma3;
      X(static_cast<Eigen::Index>(i), 0) = 1.0;
      X(static_cast<Eigen::Index>(i), 1) = std::min(s3, B);
      X(static_cast<Eigen::Index>(i), 2) = std::max(s3 - B, 0.0);
      y(static_cast<Eigen::Index>(i)) = pts[i].sigma1;
    }
    const Eigen::VectorXd c = X.colPivHouseholderQr().solve(y);
    const double ss = (X * c - y).squaredNorm();
    if (ss < best_ss) {
      best_ss = ss;
      best.break_sigma3 = B;
      best.intercept = c(0);
      best.slope_low = c(1);
      best.slope_high = c(2);
      best.valid = true;
    }
  }
  best.rms = std::sqrt(best_ss / static_cast<double>(pts.size()));
  return best;
}

}  // namespace rockdem
