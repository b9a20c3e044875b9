#include "io/vtk_writer.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "io/results.hpp"

namespace rockdem {

namespace fs = std::filesystem;

namespace {

// The appended block: per array an 8-byte length then the raw bytes.
class Appended {
 public:
  template <class T>
  std::size_t add(const std::vector<T>& v) {
    const std::size_t at = bytes_.size();
    const std::uint64_t n = v.size() * sizeof(T);
    append(&n, sizeof n);
    append(v.data(), n);
    return at;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void append(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

std::string data_arrays(const std::vector<VtuData::Array>& arrays, Appended& app) {
  std::string xml;
  for (const auto& a : arrays) {
    std::size_t offset;
    if (a.integer) {
      std::vector<std::int32_t> v(a.values.begin(), a.values.end());
      offset = app.add(v);
    } else {
      offset = app.add(a.values);
    }
    xml += fmt::format(
        "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" "
        "offset=\"{}\"/>\n",
        a.integer ? "Int32" : "Float64", a.name, a.components, offset);
  }
  return xml;
}

}  // namespace

void write_vtu(const std::string& path, const VtuData& d) {
  Appended app;
  const std::size_t npts = d.points.size() / 3, ncells = d.types.size();
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <UnstructuredGrid>\n";
  xml += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", npts, ncells);
  xml += "      <PointData>\n" + data_arrays(d.point_data, app) + "      </PointData>\n";
  xml += "      <CellData>\n" + data_arrays(d.cell_data, app) + "      </CellData>\n";
  xml += fmt::format(
      "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" "
      "format=\"appended\" offset=\"{}\"/>\n      </Points>\n",
      app.add(d.points));
  xml += "      <Cells>\n";
  xml += fmt::format(
      "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" "
      "offset=\"{}\"/>\n",
      app.add(d.connectivity));
  xml += fmt::format(
      "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{}\"/>\n",
      app.add(d.offsets));
  xml += fmt::format(
      "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"{}\"/>\n",
      app.add(d.types));
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  xml += "  <AppendedData encoding=\"raw\">\n   _";
  xml += app.bytes();
  xml += "\n  </AppendedData>\n</VTKFile>\n";
  write_file_atomically(path, xml);
}

VtkSeries::VtkSeries(std::string dir, const Simulation& sim, bool bonds)
    : dir_(std::move(dir)), bonds_(bonds), reference_(sim.particles().pos) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw Error(fmt::format("cannot create VTK directory '{}': {}", dir_, ec.message()));
  const InteractionStore& pairs = sim.interactions();
  initial_bonds_.assign(sim.particles().size(), 0);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (pairs.kind[k] == InteractionKind::kBond) {
      ++initial_bonds_[pairs.i[k]];
      ++initial_bonds_[pairs.j[k]];
    }
}

void VtkSeries::write_frame(const Simulation& sim, const std::vector<CrackRecord>& cracks,
                            double time) {
  const ParticleStore& p = sim.particles();
  const std::size_t n = p.size();
  const std::size_t frame = times_.size();

  // Particles.
  VtuData d;
  d.points.reserve(3 * n);
  std::vector<double> radius(n), disp(3 * n), vel(3 * n), broken(n, 0.0), damage(n, 0.0);
  for (const CrackRecord& c : cracks) {
    broken[c.event.a] += 1;
    broken[c.event.b] += 1;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      d.points.push_back(p.pos[i][a]);
      disp[3 * i + a] = p.pos[i][a] - reference_[i][a];
      vel[3 * i + a] = p.vel[i][a];
    }
    radius[i] = p.radius[i];
    damage[i] = initial_bonds_[i] > 0 ? broken[i] / initial_bonds_[i] : 0.0;
    d.connectivity.push_back(static_cast<std::int64_t>(i));
    d.offsets.push_back(static_cast<std::int64_t>(i + 1));
    d.types.push_back(1);  // VTK_VERTEX
  }
  d.point_data = {{"radius", 1, false, radius},
                  {"displacement", 3, false, disp},
                  {"velocity", 3, false, vel},
                  {"broken_bonds", 1, true, broken},
                  {"damage", 1, false, damage}};
  write_vtu((fs::path(dir_) / fmt::format("particles_{:04d}.vtu", frame)).string(), d);

  // Cracks as discs normal to the bond.
  VtuData c;
  constexpr int kSides = 12;
  std::vector<double> type, step, strain;
  for (const CrackRecord& r : cracks) {
    const Vec3 nrm = r.event.normal;
    // Two unit vectors spanning the crack plane.
    const Vec3 helper = std::abs(nrm.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 e1 = (1.0 / norm(cross(nrm, helper))) * cross(nrm, helper);
    const Vec3 e2 = cross(nrm, e1);
    const auto first = static_cast<std::int64_t>(c.points.size() / 3);
    for (int s = 0; s < kSides; ++s) {
      const double ang = 2.0 * kPi * s / kSides;
      const Vec3 q = r.event.position + r.event.radius * (std::cos(ang) * e1 + std::sin(ang) * e2);
      c.points.insert(c.points.end(), {q.x, q.y, q.z});
      c.connectivity.push_back(first + s);
    }
    c.offsets.push_back(static_cast<std::int64_t>(c.connectivity.size()));
    c.types.push_back(7);  // VTK_POLYGON
    type.push_back(r.event.type == CrackType::kTensile ? 0 : 1);
    step.push_back(static_cast<double>(r.event.step));
    strain.push_back(r.axial_strain);
  }
  c.cell_data = {
      {"type", 1, true, type}, {"step", 1, false, step}, {"axial_strain", 1, false, strain}};
  write_vtu((fs::path(dir_) / fmt::format("cracks_{:04d}.vtu", frame)).string(), c);

  if (bonds_) {
    VtuData b;
    b.points = d.points;
    const InteractionStore& pairs = sim.interactions();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if (pairs.kind[k] != InteractionKind::kBond) continue;
      b.connectivity.push_back(pairs.i[k]);
      b.connectivity.push_back(pairs.j[k]);
      b.offsets.push_back(static_cast<std::int64_t>(b.connectivity.size()));
      b.types.push_back(3);  // VTK_LINE
    }
    write_vtu((fs::path(dir_) / fmt::format("bonds_{:04d}.vtu", frame)).string(), b);
  }
  times_.push_back(time);
  write_collections();
}

void VtkSeries::save(ArchiveWriter& a) const {
  a.put(reference_);
  a.put(initial_bonds_);
  a.put(times_);
}

void VtkSeries::load(ArchiveReader& a) {
  a.get(reference_);
  a.get(initial_bonds_);
  a.get(times_);
}

void VtkSeries::write_collections() const {
  std::vector<std::string> kinds = {"particles", "cracks"};
  if (bonds_) kinds.push_back("bonds");
  for (const std::string& k : kinds) {
    std::string xml =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n";
    for (std::size_t f = 0; f < times_.size(); ++f)
      xml += fmt::format("    <DataSet timestep=\"{:.9g}\" file=\"{}_{:04d}.vtu\"/>\n", times_[f],
                         k, f);
    xml += "  </Collection>\n</VTKFile>\n";
    write_file_atomically((fs::path(dir_) / (k + ".pvd")).string(), xml);
  }
}

}  // namespace rockdem
