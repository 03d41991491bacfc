// Reading a finished LF_DEM run (github:ryseto/LF_DEM) for `thicket analyze`: its data_ file (time, strain,
// shear rate, viscosity per output step), its int_ file (every interacting pair with its contact state, per
// configuration output) and, when present, its input_ file (the parameters it ran with: mu).
#pragma once
#include <string>
#include <vector>

#include "engine/io/h5_reader.h"

namespace thicket {

struct LfdemRun {
  std::string dataFile, interactionFile, inputFile;  // inputFile "" when absent
  int particles = 0, dimension = 2;
  double fraction = 0;
  double stress = 0;       // target stress of the int_ file, in LF_DEM's units (critical load: sigma/sigma0)
  double mu = -1;          // mu_static from the input_ file; < 0 when it says nothing
  std::vector<double> time, strain, shearRate, viscosity, contactNumber;  // data_ rows
  std::vector<ContactNetwork> networks;  // int_ blocks: pairs with state >= 1, 0-based indices, time from data_
};

// PATH: a directory with one data_*.dat (and its int_*.dat), or a data_ file itself. Throws InputError
// naming the file and line.
LfdemRun readLfdemRun(const std::string& path);

// True when PATH looks like an LF_DEM output (a data_*.dat file, or a directory holding one).
bool isLfdemOutput(const std::string& path);

}  // namespace thicket
