// ParaView output read back with a parser of the test's own.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "helpers.hpp"
#include "io/vtk_writer.hpp"
#include "lab/lab_job.hpp"
#include "lab/tension_test.hpp"

namespace rockdem {
namespace {

namespace fs = std::filesystem;

struct ParsedArray {
  std::string type;
  int components = 1;
  std::vector<char> bytes;
};

struct ParsedVtu {
  std::size_t points = 0, cells = 0;
  std::map<std::string, ParsedArray> arrays;  // by Name ("" for the points)
};

ParsedVtu parse_vtu(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string file = ss.str();
  const std::size_t data_tag = file.find("<AppendedData encoding=\"raw\">");
  EXPECT_NE(data_tag, std::string::npos);
  const std::size_t base = file.find('_', data_tag) + 1;
  const std::string header = file.substr(0, data_tag);
  ParsedVtu v;
  std::smatch m;
  EXPECT_TRUE(std::regex_search(header, m,
                                std::regex("NumberOfPoints=\"(\\d+)\" NumberOfCells=\"(\\d+)\"")));
  v.points = std::stoul(m[1]);
  v.cells = std::stoul(m[2]);
  const std::regex arr(
      "<DataArray type=\"(\\w+)\"( Name=\"(\\w+)\")?( NumberOfComponents=\"(\\d+)\")? "
      "format=\"appended\" offset=\"(\\d+)\"/>");
  for (auto it = std::sregex_iterator(header.begin(), header.end(), arr);
       it != std::sregex_iterator(); ++it) {
    ParsedArray a;
    a.type = (*it)[1];
    a.components = (*it)[5].matched ? std::stoi((*it)[5]) : 1;
    const std::size_t off = base + std::stoul((*it)[6]);
    std::uint64_t n = 0;
    std::memcpy(&n, file.data() + off, sizeof n);
    EXPECT_LE(off + 8 + n, file.size());
    a.bytes.assign(file.data() + off + 8, file.data() + off + 8 + n);
    v.arrays[(*it)[3].matched ? std::string((*it)[3]) : std::string("points")] = std::move(a);
  }
  return v;
}

std::size_t element_size(const std::string& type) {
  if (type == "Float64" || type == "Int64") return 8;
  if (type == "Int32") return 4;
  return 1;
}

TEST(Vtk, FramesReadBackWithTheRightPointsCracksAndArrays) {
  LabJob job;
  job.bonding.gamma = 1.4;
  job.material.tensile_strength = 4e6;
  const Packing& p = test::small_packing(800);
  Specimen s = make_specimen(p, job.material, job.engine, job.bonding);
  TensionTest test(p.shape, job.tension);
  const std::string dir = (fs::temp_directory_path() / "rockdem_vtk_test").string();
  fs::remove_all(dir);
  VtkSeries vtk(dir, *s.sim, true);
  LabResult res = run_lab_test(test, *s.sim, job.lab, {}, [&](const LabRun& run) {
    const LabResult& r = run.result();
    if (r.series.size() % 20 == 1 || !r.stop_reason.empty())
      vtk.write_frame(run.sim(), r.cracks, run.sim().time());
  });
  ASSERT_GT(res.cracks.size(), 10u);
  ASSERT_GE(vtk.frames(), 2u);
  const std::size_t last = vtk.frames() - 1;

  const ParsedVtu parts = parse_vtu(fs::path(dir) / fmt::format("particles_{:04d}.vtu", last));
  EXPECT_EQ(parts.points, p.size());
  EXPECT_EQ(parts.cells, p.size());
  for (const char* name : {"radius", "displacement", "velocity", "broken_bonds", "damage", "points",
                           "connectivity", "offsets", "types"})
    ASSERT_TRUE(parts.arrays.count(name)) << name;
  for (const auto& [name, a] : parts.arrays) {
    const std::size_t per = (name == "connectivity" || name == "offsets" || name == "types")
                                ? parts.cells
                                : parts.points;
    EXPECT_EQ(a.bytes.size(), per * a.components * element_size(a.type)) << name;
  }
  double r0;
  std::memcpy(&r0, parts.arrays.at("radius").bytes.data(), 8);
  EXPECT_EQ(r0, p.radius[0]);
  // Each broken bond counts for both of its particles.
  std::int64_t broken = 0;
  const auto& bb = parts.arrays.at("broken_bonds").bytes;
  for (std::size_t i = 0; i < parts.points; ++i) {
    std::int32_t v;
    std::memcpy(&v, bb.data() + 4 * i, 4);
    broken += v;
  }
  EXPECT_EQ(broken, static_cast<std::int64_t>(2 * res.cracks.size()));

  const ParsedVtu cracks = parse_vtu(fs::path(dir) / fmt::format("cracks_{:04d}.vtu", last));
  EXPECT_EQ(cracks.cells, res.cracks.size());
  EXPECT_EQ(cracks.points, 12 * res.cracks.size());
  EXPECT_EQ(cracks.arrays.at("type").bytes.size(), 4 * res.cracks.size());

  const ParsedVtu bonds = parse_vtu(fs::path(dir) / fmt::format("bonds_{:04d}.vtu", last));
  EXPECT_EQ(bonds.cells, s.sim->interactions().count(InteractionKind::kBond));

  // The series file lists every frame.
  std::ifstream pvd(fs::path(dir) / "particles.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  std::size_t listed = 0;
  for (std::size_t at = 0; (at = text.str().find("<DataSet", at)) != std::string::npos; ++at)
    ++listed;
  EXPECT_EQ(listed, vtk.frames());
}

}  // namespace
}  // namespace rockdem
