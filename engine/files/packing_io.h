// Configuration files: LF_DEM's text packings (docs/outputs.md, docs/commands.md) and the project's own text
// format.
#pragma once
#include <string>
#include <vector>

#include "engine/core/errors.h"
#include "engine/core/particles.h"

namespace thicket {

// The whitespace-separated numbers of one line, each finite; where ("file:line") prefixes the message.
std::vector<double> numbersOf(const std::string& text, const std::string& where);

// Reads either format (told apart by the first line). Throws InputError naming file and line.
Packing readPacking(const std::string& path);

// LF_DEM text: "# np1 np2 vf lx ly lz vf1 vf2 disp", the values, then "x y z a" per particle.
void writeLfdemPacking(const Packing& p, const std::string& path);
// The project's own: "# thicket-packing 1", "# dimension n lx ly lz offset strain", the values, "x y z a" lines.
void writeThicketPacking(const Packing& p, const std::string& path);


}  // namespace thicket
