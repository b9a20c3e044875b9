// The particle store: every per-particle quantity in its own flat array
// (structure of arrays), indexed by particle number. Hot loops take the
// arrays they need; nothing here knows about bonds or walls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.hpp"

namespace rockdem {

// Per-particle flags (bit set).
enum ParticleFlag : std::uint8_t {
  kFree = 0,
  // Velocity and angular velocity are prescribed: forces do not change them,
  // the position still follows the velocity (loading zones of the tension test).
  kVelocityDriven = 1u << 0,
};

struct ParticleStore {
  std::vector<Vec3> pos;        // centre position [m]
  std::vector<Vec3> vel;        // velocity [m/s] (at the half step in leapfrog)
  std::vector<Vec3> angvel;     // angular velocity [rad/s]
  std::vector<Vec3> force;      // resultant force of the current step [N]
  std::vector<Vec3> torque;     // resultant torque of the current step [N m]
  std::vector<double> radius;   // [m]
  std::vector<double> mass;     // [kg]
  std::vector<double> inertia;  // moment of inertia of the sphere, 2/5 m R^2 [kg m^2]
  std::vector<std::uint8_t> flags;

  std::size_t size() const { return radius.size(); }
  bool empty() const { return radius.empty(); }

  // Appends a sphere at rest of uniform density rho.
  void add(const Vec3& x, double r, double rho);

  void reserve(std::size_t n);
  void clear();

  // Reorders every array so that new index k holds old particle order[k].
  void permute(std::span<const std::uint32_t> order);

  bool driven(std::size_t i) const { return (flags[i] & kVelocityDriven) != 0; }

  void save(class ArchiveWriter& a) const;
  void load(class ArchiveReader& a);
};

// Mass and moment of inertia of a sphere of radius r and density rho.
double sphere_mass(double r, double rho);
double sphere_inertia(double r, double mass);

}  // namespace rockdem
