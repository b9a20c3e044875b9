// Packing files in the plain `x y z r` text format (one sphere per line, SI
// units, lines starting with '#' are comments), the format YADE reads with
// ymport.textExt(file, 'x_y_z_r') and writes with export.text. rockdem adds
// a comment line `# shape prism WX WY H` or `# shape cylinder D H` so that
// its own files carry the specimen outline.
#pragma once

#include <cstddef>
#include <string>

#include "geometry/packing.hpp"

namespace rockdem {

// Writes with 17 significant digits, so that reading back is exact.
void write_packing(const std::string& path, const Packing& p, const std::string& comment = "");

// Reads a packing; throws Error naming the file and line of anything wrong
// (not four numbers, a non-finite value, a radius <= 0). Without a shape
// line, the shape is the bounding box of the spheres, moved to the origin.
Packing read_packing(const std::string& path);

// The spheres a packing file holds (its lines that are neither blank nor
// comments), without reading their numbers: what a run of it will need
// memory for. 0 when the file cannot be read (reading it says why).
std::size_t count_packing_spheres(const std::string& path);

}  // namespace rockdem
