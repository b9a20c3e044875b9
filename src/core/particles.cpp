#include "core/particles.hpp"

#include "core/serialize.hpp"
#include "core/units.hpp"

namespace rockdem {

double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * kPi * r * r * r;
}
double sphere_inertia(double r, double mass) {
  return 0.4 * mass * r * r;
}

void ParticleStore::add(const Vec3& x, double r, double rho) {
  pos.push_back(x);
  vel.push_back({});
  angvel.push_back({});
  force.push_back({});
  torque.push_back({});
  radius.push_back(r);
  const double m = sphere_mass(r, rho);
  mass.push_back(m);
  inertia.push_back(sphere_inertia(r, m));
  flags.push_back(kFree);
}

void ParticleStore::reserve(std::size_t n) {
  pos.reserve(n);
  vel.reserve(n);
  angvel.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  radius.reserve(n);
  mass.reserve(n);
  inertia.reserve(n);
  flags.reserve(n);
}

void ParticleStore::clear() {
  *this = ParticleStore{};
}

void ParticleStore::save(ArchiveWriter& a) const {
  a.put(pos);
  a.put(vel);
  a.put(angvel);
  a.put(force);
  a.put(torque);
  a.put(radius);
  a.put(mass);
  a.put(inertia);
  a.put(flags);
}

void ParticleStore::load(ArchiveReader& a) {
  a.get(pos);
  a.get(vel);
  a.get(angvel);
  a.get(force);
  a.get(torque);
  a.get(radius);
  a.get(mass);
  a.get(inertia);
  a.get(flags);
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, std::span<const std::uint32_t> order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void ParticleStore::permute(std::span<const std::uint32_t> order) {
  apply_order(pos, order);
  apply_order(vel, order);
  apply_order(angvel, order);
  apply_order(force, order);
  apply_order(torque, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inertia, order);
  apply_order(flags, order);
}

}  // namespace rockdem
