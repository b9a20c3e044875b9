// Packing files in the plain `x y z r` text format (one sphere per line, SI
// units, lines starting with '#' are comments), the format YADE reads with
// ymport.textExt(file, 'x_y_z_r') and writes with export.text. rockdem adds
// a comment line `# shape prism WX WY H` or `# shape cylinder D H` so that
// its own files carry the specimen outline.
#pragma once

#include <string>

#include "geometry/packing.hpp"

namespace rockdem {

// Writes with 17 significant digits, so that reading back is exact.
void write_packing(const std::string& path, const Packing& p, const std::string& comment = "");

// Reads a packing; throws Error naming the file and line of anything wrong
// (not four numbers, a non-finite value, a radius <= 0). Without a shape
// line, the shape is the bounding box of the spheres, moved to the origin.
Packing read_packing(const std::string& path);

}  // namespace rockdem
