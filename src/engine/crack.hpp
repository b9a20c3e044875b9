// A broken bond: the micro-crack of the paper's Figs. 5, 17 and 19.
#pragma once

#include <cstdint>

#include "core/vec3.hpp"

namespace rockdem {

enum class CrackType : std::uint8_t { kTensile = 0, kShear = 1 };

inline const char* crack_type_name(CrackType t) {
  return t == CrackType::kTensile ? "tensile" : "shear";
}

struct CrackEvent {
  std::uint64_t step;  // step at which the bond broke
  std::uint32_t a, b;  // the two particles
  CrackType type;
  Vec3 position;  // contact point [m]
  Vec3 normal;    // unit normal of the bond (crack plane normal)
  double radius;  // interaction radius min(Ra, Rb): the crack disc has area A_int [m]
};

}  // namespace rockdem
