// ParaView output: VTK XML unstructured grids (.vtu) with raw binary
// appended data, collected in .pvd time series.
//  - particles_NNNN.vtu: one point per sphere with radius, displacement,
//    velocity, broken bonds and damage (broken / initial bonds);
//  - cracks_NNNN.vtu: every crack so far as a disc (a 12-gon of the bond's
//    interaction radius, normal to the bond) with type, step, axial strain;
//  - bonds_NNNN.vtu (optional): the intact bonds as lines.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/serialize.hpp"
#include "engine/simulation.hpp"
#include "lab/lab_run.hpp"

namespace rockdem {

class VtkSeries {
 public:
  // Writes into dir; `reference` are the positions displacements count from.
  VtkSeries(std::string dir, const Simulation& sim, bool bonds = false);

  // One frame at simulation time `time`, with the cracks so far.
  void write_frame(const Simulation& sim, const std::vector<CrackRecord>& cracks, double time);
  // Rewrites the .pvd files that list the frames (called after each frame,
  // so an interrupted run still has a readable series).
  void write_collections() const;

  std::size_t frames() const { return times_.size(); }

  // For checkpoints: the reference positions and frames so far.
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  std::string dir_;
  bool bonds_;
  std::vector<Vec3> reference_;
  std::vector<std::int32_t> initial_bonds_;  // per particle
  std::vector<double> times_;
};

// A .vtu file with points, cells and named data arrays, written with raw
// appended binary data (little-endian, UInt64 headers). Exposed for tests.
struct VtuData {
  std::vector<double> points;  // x y z per point
  std::vector<std::int64_t> connectivity;
  std::vector<std::int64_t> offsets;  // end of each cell in connectivity
  std::vector<std::uint8_t> types;    // VTK cell types (1 vertex, 3 line, 7 polygon)
  struct Array {
    std::string name;
    int components;
    bool integer;  // Int32 if true, Float64 otherwise
    std::vector<double> values;
  };
  std::vector<Array> point_data, cell_data;
};
void write_vtu(const std::string& path, const VtuData& d);

}  // namespace rockdem
