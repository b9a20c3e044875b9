#include "geometry/specimen_shape.hpp"

#include <fmt/format.h>

namespace rockdem {

std::string SpecimenShape::describe() const {
  if (is_cylinder()) return fmt::format("cylinder d = {:g} m, h = {:g} m", wx, height);
  return fmt::format("prism {:g} x {:g} x {:g} m", wx, wy, height);
}

}  // namespace rockdem
