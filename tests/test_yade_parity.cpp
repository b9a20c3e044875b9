// Parity with the paper's own code, step by step: the few-sphere cases of
// tests/parity/cases.toml run through rockdem's whole step() and compared
// with the forces and torques YADE's JCFpm gave on the same spheres
// (tests/parity/<case>.csv, recorded by scripts/yade_parity.sh). Every
// sphere is driven, so both codes see the same positions and the difference
// is the law's alone. docs/PARITY.md lists the cases and the measured
// differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/units.hpp"
#include "engine/simulation.hpp"
#include "helpers.hpp"

namespace rockdem {
namespace {

const std::string kDir = std::string(ROCKDEM_SOURCE_DIR) + "/tests/parity/";

// Step by step, every component within this fraction of the largest force
// (torque) of the case.
constexpr double kTolerance = 1e-9;

Vec3 vec(const toml::node_view<const toml::node>& n) {
  Vec3 v{};
  if (const toml::array* a = n.as_array())
    for (std::size_t c = 0; c < 3; ++c) v[static_cast<int>(c)] = a->get(c)->value_or(0.0);
  return v;
}

std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {  // the column names
      header = false;
      continue;
    }
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// Runs one case in rockdem: per step, the force on the last sphere and the
// torques on every sphere (the columns of the YADE file after "step").
std::vector<std::vector<double>> run_case(const toml::table& material, const toml::table& c) {
  Material m;
  m.density = material["density"].value_or(0.0);
  m.young_eq = material["young_eq"].value_or(0.0);
  m.kn_over_ks = material["kn_over_ks"].value_or(0.0);
  m.tensile_strength = material["tensile_strength"].value_or(0.0);
  m.cohesion = material["cohesion"].value_or(0.0);
  m.friction_angle = deg_to_rad(material["friction_angle_deg"].value_or(0.0));
  m.residual_friction_angle = m.friction_angle;

  const toml::array& radii = *c["radii"].as_array();
  ParticleStore p;
  p.add(c["a"] ? vec(c["a"]) : Vec3{}, radii.get(0)->value_or(0.0), m.density);
  if (radii.size() > 1) p.add(vec(c["b"]), radii.get(1)->value_or(0.0), m.density);
  for (std::size_t i = 0; i < p.size(); ++i) p.flags[i] = kVelocityDriven;

  EngineOptions opt;
  opt.damping = 0.0;
  opt.time_step = c["dt"].value_or(0.0);
  Simulation sim(std::move(p), m, opt);
  sim.bond(c["gamma"].value_or(1.0));
  if (const auto mu = c["platen_friction"].value<double>()) {
    Wall w;  // the plane z = 0, specimen above
    w.axis = 2;
    w.side = +1;
    w.friction = *mu;
    sim.walls().push_back(w);
  }

  const toml::array& phases = *c["phase"].as_array();
  const auto steps = c["steps"].value_or(0);
  std::vector<std::vector<double>> rows;
  ParticleStore& q = sim.particles();
  for (int step = 0; step < steps; ++step) {
    for (const toml::node& n : phases) {
      const toml::table& ph = *n.as_table();
      if (ph["from"].value_or(-1) != step) continue;
      q.vel[0] = vec(ph["va"]);
      q.angvel[0] = vec(ph["wa"]);
      if (q.size() > 1) {
        q.vel[1] = vec(ph["vb"]);
        q.angvel[1] = vec(ph["wb"]);
      }
    }
    sim.step();
    const Vec3 f = q.force[q.size() - 1];
    std::vector<double> row{static_cast<double>(step), f.x, f.y, f.z};
    for (std::size_t i = 0; i < q.size(); ++i)
      for (int a = 0; a < 3; ++a) row.push_back(q.torque[i][a]);
    rows.push_back(row);
  }
  return rows;
}

class YadeParity : public ::testing::TestWithParam<std::string> {};

TEST_P(YadeParity, ForcesAndTorquesEqualYadesStepByStep) {
  const toml::table spec = toml::parse_file(kDir + "cases.toml");
  const toml::table* found = nullptr;
  for (const toml::node& n : *spec["case"].as_array())
    if (n.as_table()->at_path("name").value_or(std::string()) == GetParam()) found = n.as_table();
  ASSERT_NE(found, nullptr) << GetParam() << " is not in cases.toml";
  const auto yade = read_csv(kDir + GetParam() + ".csv");
  const auto ours = run_case(*spec["material"].as_table(), *found);
  ASSERT_EQ(yade.size(), ours.size());
  ASSERT_FALSE(yade.empty());

  // Scales: the largest force and the largest torque YADE reports.
  double f_scale = 0.0, t_scale = 0.0;
  for (const auto& r : yade) {
    for (std::size_t c = 1; c <= 3; ++c) f_scale = std::max(f_scale, std::abs(r[c]));
    for (std::size_t c = 4; c < r.size(); ++c) t_scale = std::max(t_scale, std::abs(r[c]));
  }
  ASSERT_GT(f_scale, 0.0);  // every case loads its spheres
  double worst_f = 0.0, worst_t = 0.0;
  for (std::size_t s = 0; s < yade.size(); ++s) {
    ASSERT_EQ(yade[s].size(), ours[s].size());
    for (std::size_t c = 1; c < yade[s].size(); ++c) {
      const double diff = std::abs(yade[s][c] - ours[s][c]);
      double& worst = c <= 3 ? worst_f : worst_t;
      const double scale = c <= 3 ? f_scale : t_scale;
      worst = std::max(worst, scale > 0.0 ? diff / scale : diff);
      ASSERT_LE(diff, kTolerance * (c <= 3 ? f_scale : std::max(t_scale, 1e-300)))
          << GetParam() << ", step " << s << ", column " << c << ": YADE " << yade[s][c]
          << ", rockdem " << ours[s][c];
    }
  }
  RecordProperty("worst_force_difference", std::to_string(worst_f));
  RecordProperty("worst_torque_difference", std::to_string(worst_t));
  std::printf("  %s: worst difference %.2e of the peak force, %.2e of the peak torque\n",
              GetParam().c_str(), worst_f, worst_t);
}

INSTANTIATE_TEST_SUITE_P(Cases, YadeParity,
                         ::testing::Values("tension_rupture", "overlap_rupture",
                                           "shear_translation", "shear_rotation", "twist_and_roll",
                                           "precompressed_sliding", "gapped_bond",
                                           "sphere_platen"));

// --- 10 000 spheres: the packing YADE made, the curves YADE recorded ---

// A number after "key": in a JSON text (summary.json and YADE's record are
// flat enough for this).
double json_number(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + key.size() + 3));
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Stress-strain columns of a CSV: rockdem's series.csv (axial_strain,
// axial_stress minus lateral_stress) or YADE's record (axial_strain,
// axial_stress).
struct Curve {
  std::vector<double> strain, stress;
  double peak() const { return *std::max_element(stress.begin(), stress.end()); }
  // Linear interpolation; NaN past the end.
  double at(double e) const {
    if (e <= strain.front()) return stress.front() * e / strain.front();
    for (std::size_t k = 1; k < strain.size(); ++k)
      if (strain[k] >= e)
        return stress[k - 1] +
               (e - strain[k - 1]) / (strain[k] - strain[k - 1]) * (stress[k] - stress[k - 1]);
    return std::nan("");
  }
};

// A CSV file's columns by name and its rows of numbers ('#' lines skipped).
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  // The index of column n; names.size() when there is none.
  std::size_t column(const std::string& n) const {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  }
};

Table read_table(const std::string& path) {
  std::ifstream in(path);
  Table t;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells = test::csv_cells(line);
    if (t.names.empty()) {
      t.names = cells;
      continue;
    }
    std::vector<double> v;
    for (const std::string& cell : cells) v.push_back(std::stod(cell));
    t.rows.push_back(v);
  }
  return t;
}

Curve read_curve(const std::string& path) {
  const Table t = read_table(path);
  const std::size_t e = t.column("axial_strain"), s = t.column("axial_stress"),
                    l = t.column("lateral_stress");
  Curve c;
  for (const std::vector<double>& v : t.rows) {
    c.strain.push_back(v[e]);
    c.stress.push_back(v[s] - (l < v.size() ? v[l] : 0.0));
  }
  return c;
}

// The largest |ours - YADE| at YADE's records up to `fraction` of its peak,
// as a fraction of that peak; infinity if our curve ends before.
double largest_difference(const Curve& yade, const Curve& ours, double fraction) {
  const double peak = yade.peak();
  double worst = 0.0;
  for (std::size_t k = 0; k < yade.strain.size() && yade.stress[k] <= fraction * peak; ++k) {
    const double s = ours.at(yade.strain[k]);
    if (std::isnan(s)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(s - yade.stress[k]) / peak);
  }
  return worst;
}

// Every check below is on the peak and the curve before it: the runs stop
// once the stress has fallen to 80 % of the peak rather than the default
// 50 % (the suite's time; the peak itself is the same).
constexpr const char* kStopSoonAfterThePeak = " --set test.stop_fraction=0.8";
// YADE loads at a constant rate: so does rockdem here (not its adaptive rate).
constexpr const char* kConstantRate = " --set test.loading=constant";

// The time step YADE ran a recorded curve with, to all its digits (its
// "time_step"; scripts/parity/yade_lab.py takes it from rockdem's summary
// of the run it mirrors): the same spheres, the same parameters and the
// same step, whatever rockdem's own choice of step is now. All the digits
// matter: the UCS peak on this packing moves by 12 % when the step is
// rounded to the 6 digits of the CSV's header (a relative change of 4e-8),
// while the curve up to 70 % of the peak stays within 1.2 %.
std::string yade_time_step(const std::string& json) {
  return fmt::format(" --set engine.time_step={:.17g}", json_number(json, "time_step"));
}

class YadeParity10k : public ::testing::TestWithParam<std::string> {};

// Direct tension on YADE's 10 518-sphere packing for a row of Table 2: the
// same bonds, the tensile strength within 3 % and the curve within 3 % of
// the peak up to 90 % of YADE's (issue 15's checks).
TEST_P(YadeParity10k, TensionMatchesYadesRecordedCurve) {
  const std::string gamma = GetParam();
  const std::string out =
      (std::filesystem::temp_directory_path() / ("rockdem_parity_" + gamma)).string();
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(ROCKDEM_BINARY) + " run " + ROCKDEM_SOURCE_DIR +
                          "/examples/table2-gamma" + gamma +
                          ".toml --set test.type=tension --set specimen.packing=" + kDir +
                          "yade-packing.txt --out " + out + kStopSoonAfterThePeak + kConstantRate +
                          yade_time_step(slurp(kDir + "10k/yade-tension-gamma" + gamma + ".json")) +
                          " --quiet >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string yade_json = slurp(kDir + "10k/yade-tension-gamma" + gamma + ".json");
  const std::string summary = slurp(out + "/summary.json");
  EXPECT_EQ(json_number(summary, "bonds"), json_number(yade_json, "bonds"));
  const Curve yade = read_curve(kDir + "10k/yade-tension-gamma" + gamma + ".csv");
  const Curve ours = read_curve(out + "/series.csv");
  const double peak = yade.peak();
  EXPECT_NEAR(ours.peak() / peak, 1.0, 0.03) << "rockdem " << ours.peak() << ", YADE " << peak;
  const double worst = largest_difference(yade, ours, 0.9);
  EXPECT_LT(worst, 0.03);
  std::printf("  gamma %s: peak %.3f MPa (YADE %.3f), curve within %.2f %% of the peak\n",
              gamma.c_str(), ours.peak() / 1e6, peak / 1e6, 100 * worst);
  std::filesystem::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Table2, YadeParity10k, ::testing::Values("1.00", "1.25", "1.50"));

// The Table 3 granite UCS on the same packing, at twice the default rate (as
// YADE's recorded run), with the gamma_int YADE used: the same bonds, the
// peak within 7 %, the curve within 3 % of the peak up to 70 % of YADE's.
// (Up to 90 % the curves differ by 6-7 % of the peak at one local stress
// drop near 75 %, whose timing differs by ~0.005 % strain; two rockdem runs
// that differ only in the order of the force sums differ there by 3.9 %:
// docs/PARITY.md.)
TEST(YadeParity10kUcs, GraniteMatchesYadesRecordedCurve) {
  const std::string out = (std::filesystem::temp_directory_path() / "rockdem_parity_ucs").string();
  std::filesystem::remove_all(out);
  const std::string yade_json = slurp(kDir + "10k/yade-ucs-granite.json");
  const double gamma = json_number(yade_json, "gamma_int");
  // examples/granite-table3.toml bonding by YADE's gamma_int instead of N = 13.
  const std::string config = out + ".toml";
  {
    std::ifstream in(std::string(ROCKDEM_SOURCE_DIR) + "/examples/granite-table3.toml");
    std::ofstream to(config);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("coordination", 0) != 0) to << line << '\n';
  }
  const std::string cmd =
      std::string(ROCKDEM_BINARY) + " run " + config + " --set specimen.packing=" + kDir +
      "yade-packing.txt" + " --set test.strain_per_transit=8e-6 --out " + out +
      yade_time_step(yade_json) + kStopSoonAfterThePeak + kConstantRate + " --quiet" +
      fmt::format(" --set specimen.gamma_int={}", gamma) + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string summary = slurp(out + "/summary.json");
  EXPECT_EQ(json_number(summary, "bonds"), json_number(yade_json, "bonds"));
  const Curve yade = read_curve(kDir + "10k/yade-ucs-granite.csv");
  const Curve ours = read_curve(out + "/series.csv");
  const double peak = yade.peak();
  EXPECT_NEAR(ours.peak() / peak, 1.0, 0.07) << "rockdem " << ours.peak() << ", YADE " << peak;
  const double worst = largest_difference(yade, ours, 0.7);
  EXPECT_LT(worst, 0.03);
  std::printf("  UCS: peak %.3f MPa (YADE %.3f), curve to 70 %% within %.2f %% of the peak\n",
              ours.peak() / 1e6, peak / 1e6, 100 * worst);
  std::filesystem::remove_all(out);
}

// The elastic E and nu on the middle half's gauge (docs/elasticity.md):
// YADE's recorded run (scripts/parity/yade_lab.py with `gauge`, on YADE's
// packing, bonds that cannot break, to 0.03 % strain) read as rockdem's curve
// analysis reads its gauge, the least-squares slopes over 10-50 % of the
// last stress. Measured: nu 0.2073 / 0.2077 at kn/ks 2.5, E 73.9 / 74.1 GPa.
class YadeParityElastic : public ::testing::TestWithParam<std::string> {};

TEST_P(YadeParityElastic, GaugeNuAndEAreYades) {
  const std::string k = GetParam();
  const std::string record = kDir + "10k/yade-elastic-k" + k;
  const std::string yade_json = slurp(record + ".json");
  const std::string out =
      (std::filesystem::temp_directory_path() / ("rockdem_parity_elastic_" + k)).string();
  std::filesystem::remove_all(out);
  const std::string cmd =
      std::string(ROCKDEM_BINARY) + " run " + ROCKDEM_SOURCE_DIR +
      "/examples/granite.toml --set test.type=ucs --set specimen.packing=" + kDir +
      "yade-packing.txt --set test.strain_per_transit=8e-6 --set material.tensile_strength=1e12 "
      "--set material.cohesion=1e13 --set test.max_strain=3e-4 --set material.kn_over_ks=" +
      k + kConstantRate + yade_time_step(yade_json) + " --out " + out + " --quiet >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string summary = slurp(out + "/summary.json");
  EXPECT_EQ(json_number(summary, "bonds"), json_number(yade_json, "bonds"));
  // YADE's gauge: the slopes of -(exx + eyy)/2 and of the stress against -ezz.
  const Table yade = read_table(record + ".csv");
  const std::size_t s = yade.column("axial_stress"), xx = yade.column("gauge_exx"),
                    yy = yade.column("gauge_eyy"), zz = yade.column("gauge_ezz");
  ASSERT_LT(std::max({s, xx, yy, zz}), yade.names.size()) << "a column is missing in " << record;
  const auto& rows = yade.rows;
  double top = 0.0;
  for (const auto& r : rows) top = std::max(top, r[s]);
  std::vector<double> axial, lateral, stress;
  for (const auto& r : rows)
    if (r[s] >= 0.1 * top && r[s] <= 0.5 * top) {
      axial.push_back(-r[zz]);
      lateral.push_back(0.5 * (r[xx] + r[yy]));
      stress.push_back(r[s]);
    }
  ASSERT_GE(axial.size(), 5u);
  auto slope = [&](const std::vector<double>& y) {
    const double n = static_cast<double>(axial.size());
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < axial.size(); ++i) mx += axial[i] / n, my += y[i] / n;
    for (std::size_t i = 0; i < axial.size(); ++i)
      sxy += (axial[i] - mx) * (y[i] - my), sxx += (axial[i] - mx) * (axial[i] - mx);
    return sxy / sxx;
  };
  const double yade_nu = slope(lateral), yade_e = slope(stress);
  const double nu = json_number(summary, "gauge_poisson_ratio");
  const double e = json_number(summary, "gauge_young_modulus");
  EXPECT_NEAR(nu, yade_nu, 0.002) << "kn/ks " << k;
  EXPECT_NEAR(e / yade_e, 1.0, 0.01) << "kn/ks " << k;
  std::printf("  kn/ks %s: nu %.4f (YADE %.4f), E %.2f GPa (YADE %.2f)\n", k.c_str(), nu, yade_nu,
              e / 1e9, yade_e / 1e9);
  std::filesystem::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(KnOverKs, YadeParityElastic, ::testing::Values("2.5", "10"));

}  // namespace
}  // namespace rockdem
