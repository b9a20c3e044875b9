// Every pair the engine looks at, in flat arrays sorted by (i, j), i < j:
// the bonds, the frictional contacts, and the neighbour pairs within the
// Verlet skin that may come into contact before the next rebuild (kind
// kNone). One array per field (structure of arrays), so the force kernel
// reads and writes them a SIMD pack at a time. Slots never move between
// rebuilds, so the per-particle adjacency that gathers forces in a fixed
// order stays valid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "physics/bond_law.hpp"

namespace rockdem {

struct InteractionStore {
  std::vector<std::uint32_t> i, j;  // particle indices, i < j

  // The bond law history (PairState, field by field).
  std::vector<double> d_eq;
  std::vector<double> max_opening;
  std::vector<double> shear_x, shear_y, shear_z;
  std::vector<InteractionKind> kind;
  std::vector<std::uint8_t> unbreakable;

  // Written by the force stage, read by the gather: the force on j (i gets
  // the opposite) and the torque it exerts on i and on j, arm x force with
  // the arm from the centre to the contact point.
  std::vector<double> force_x, force_y, force_z;
  std::vector<double> torque_i_x, torque_i_y, torque_i_z;
  std::vector<double> torque_j_x, torque_j_y, torque_j_z;

  // Which slots each particle p belongs to, in slot order (so the force sum
  // of every particle has the same order for any thread count): first the
  // slots where p is j, listed in j_slot[j_offset[p] .. j_offset[p+1]) (their
  // i is smaller, so they come first), then the slots where p is i, which
  // are contiguous because slots are sorted by i: [i_begin[p], i_begin[p+1]).
  std::vector<std::uint32_t> i_begin;
  std::vector<std::uint32_t> j_offset;
  std::vector<std::uint32_t> j_slot;

  std::size_t size() const { return i.size(); }
  void clear();
  void reserve(std::size_t n);
  void push(std::uint32_t a, std::uint32_t b, const PairState& s);

  PairState state(std::size_t k) const {
    return {d_eq[k], {shear_x[k], shear_y[k], shear_z[k]}, max_opening[k], kind[k],
            unbreakable[k] != 0};
  }
  void set_state(std::size_t k, const PairState& s) {
    d_eq[k] = s.d_eq;
    shear_x[k] = s.shear_force.x;
    shear_y[k] = s.shear_force.y;
    shear_z[k] = s.shear_force.z;
    max_opening[k] = s.max_opening;
    kind[k] = s.kind;
    unbreakable[k] = s.unbreakable;
  }
  Vec3 shear_force(std::size_t k) const { return {shear_x[k], shear_y[k], shear_z[k]}; }
  Vec3 force(std::size_t k) const { return {force_x[k], force_y[k], force_z[k]}; }
  Vec3 torque_i(std::size_t k) const { return {torque_i_x[k], torque_i_y[k], torque_i_z[k]}; }
  Vec3 torque_j(std::size_t k) const { return {torque_j_x[k], torque_j_y[k], torque_j_z[k]}; }
  void set_output(std::size_t k, const Vec3& f, const Vec3& ti, const Vec3& tj) {
    force_x[k] = f.x;
    force_y[k] = f.y;
    force_z[k] = f.z;
    torque_i_x[k] = ti.x;
    torque_i_y[k] = ti.y;
    torque_i_z[k] = ti.z;
    torque_j_x[k] = tj.x;
    torque_j_y[k] = tj.y;
    torque_j_z[k] = tj.z;
  }

  void build_adjacency(std::size_t particle_count);

  std::size_t count(InteractionKind k) const;
  // Bytes held by the arrays (capacity), for the memory figures.
  std::size_t bytes() const;
};

}  // namespace rockdem
