// A 3-vector with the few operations the physics needs. Vec3 holds doubles;
// the template Vec3T also holds SIMD packs (core/simd.hpp), so the same
// physics formulas run one pair at a time or eight at a time. A plain
// aggregate, so arrays of it are flat and trivially copyable.
#pragma once

#include <cmath>
#include <type_traits>

// The per-interaction functions of the physics layer are small but called
// from the hottest loop; this makes sure the compiler inlines them.
#if defined(__GNUC__)
#define ROCKDEM_INLINE inline __attribute__((always_inline))
#else
#define ROCKDEM_INLINE inline
#endif

namespace rockdem {

template <class T>
struct Vec3T {
  T x{}, y{}, z{};

  constexpr T& operator[](int a) { return a == 0 ? x : (a == 1 ? y : z); }
  constexpr const T& operator[](int a) const { return a == 0 ? x : (a == 1 ? y : z); }

  constexpr Vec3T& operator+=(const Vec3T& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3T& operator-=(const Vec3T& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3T& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};

using Vec3 = Vec3T<double>;

// A scalar that may multiply a Vec3T<T>: a double, or a T.
template <class S, class T>
concept ScalarFor = std::is_arithmetic_v<S> || std::is_same_v<S, T>;

template <class T>
ROCKDEM_INLINE constexpr Vec3T<T> operator+(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
ROCKDEM_INLINE constexpr Vec3T<T> operator-(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
ROCKDEM_INLINE constexpr Vec3T<T> operator-(const Vec3T<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T, ScalarFor<T> S>
ROCKDEM_INLINE constexpr Vec3T<T> operator*(const S& s, const Vec3T<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T, ScalarFor<T> S>
ROCKDEM_INLINE constexpr Vec3T<T> operator*(const Vec3T<T>& a, const S& s) {
  return {s * a.x, s * a.y, s * a.z};
}
constexpr bool operator==(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

template <class T>
ROCKDEM_INLINE constexpr T dot(const Vec3T<T>& a, const Vec3T<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
ROCKDEM_INLINE constexpr Vec3T<T> cross(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
ROCKDEM_INLINE constexpr T norm2(const Vec3T<T>& a) {
  return dot(a, a);
}
template <class T>
ROCKDEM_INLINE T norm(const Vec3T<T>& a) {
  using std::sqrt;
  return sqrt(dot(a, a));
}

// Rotates v about the unit axis k by angle (radians), Rodrigues' formula.
inline Vec3 rotate_about(const Vec3& v, const Vec3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return c * v + s * cross(k, v) + (1.0 - c) * dot(k, v) * k;
}

}  // namespace rockdem
