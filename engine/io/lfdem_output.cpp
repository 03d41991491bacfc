#include "engine/io/lfdem_output.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/core/errors.h"

namespace fs = std::filesystem;

namespace thicket {
namespace {

bool startsWith(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

std::vector<fs::path> dataFilesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && startsWith(e.path().filename().string(), "data_") && e.path().extension() == ".dat")
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

double numberAt(const std::string& text, const std::string& file, int line, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v))
    throw InputError(file + ":" + std::to_string(line) + ": " + what + " '" + text + "' is not a number");
  return v;
}

// "# key value" header lines and "#k: name" column lines; the data rows after them.
void readData(LfdemRun& r) {
  std::ifstream in(r.dataFile);
  if (!in) throw InputError(r.dataFile + ": cannot open");
  std::map<std::string, int> column;  // column name -> 0-based index
  std::string line;
  int lineNo = 0;
  double ly = -1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      std::istringstream h(line.substr(1));
      std::string key;
      h >> key;
      if (key == "np") h >> r.particles;
      else if (key == "VF") h >> r.fraction;
      else if (key == "Ly") h >> ly;
      else if (!key.empty() && key.back() == ':' && key.find('-') == std::string::npos) {
        const int k = std::atoi(key.c_str());
        std::string name;
        std::getline(h, name);
        name.erase(0, name.find_first_not_of(' '));
        if (k > 0 && !column.count(name)) column[name] = k - 1;
      }
      continue;
    }
    for (const char* need : {"time", "cumulated shear strain", "shear rate", "viscosity"})
      if (!column.count(need))
        throw InputError(r.dataFile + ": no column '" + need + "' in its header: not an LF_DEM data_ file");
    std::istringstream row(line);
    std::vector<std::string> cells;
    for (std::string c; row >> c;) cells.push_back(c);
    auto cell = [&](const char* name) {
      const int k = column.at(name);
      if (k >= static_cast<int>(cells.size()))
        throw InputError(r.dataFile + ":" + std::to_string(lineNo) + ": the row has " + std::to_string(cells.size()) +
                         " columns, '" + name + "' is column " + std::to_string(k + 1));
      return numberAt(cells[k], r.dataFile, lineNo, name);
    };
    r.time.push_back(cell("time"));
    r.strain.push_back(cell("cumulated shear strain"));
    r.shearRate.push_back(cell("shear rate"));
    r.viscosity.push_back(cell("viscosity"));
    r.contactNumber.push_back(column.count("contact number") ? cell("contact number") : NAN);
  }
  if (r.particles <= 0) throw InputError(r.dataFile + ": no '# np N' header line: not an LF_DEM data_ file");
  if (r.time.size() < 2) throw InputError(r.dataFile + ": fewer than two data rows");
  r.dimension = ly == 0 ? 2 : 3;
}

// Blocks start with "# cumulated strain : X" (then shear disp, shear rate, target stress); rows are
// "i j state ..." with 0-based labels.
void readInteractions(LfdemRun& r) {
  std::ifstream in(r.interactionFile);
  if (!in) throw InputError(r.interactionFile + ": cannot open (LF_DEM writes it with out_data_interaction = true)");
  std::string line;
  int lineNo = 0;
  ContactNetwork* block = nullptr;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string key = line.substr(1, colon - 1);
      key.erase(0, key.find_first_not_of(' '));
      key.erase(key.find_last_not_of(' ') + 1);
      const std::string value = line.substr(colon + 1);
      if (key == "cumulated strain") {
        r.networks.emplace_back();
        block = &r.networks.back();
        block->strain = numberAt(value, r.interactionFile, lineNo, "cumulated strain");
      } else if (key == "target stress" && block) {
        r.stress = numberAt(value, r.interactionFile, lineNo, "target stress");
      }
      continue;
    }
    if (!block) throw InputError(r.interactionFile + ":" + std::to_string(lineNo) + ": a pair before any '# cumulated strain' line");
    std::istringstream row(line);
    double i, j, state;
    if (!(row >> i >> j >> state))
      throw InputError(r.interactionFile + ":" + std::to_string(lineNo) + ": expected 'i j state ...'");
    if (i < 0 || j < 0 || i >= r.particles || j >= r.particles || i == j || i != std::floor(i) || j != std::floor(j))
      throw InputError(r.interactionFile + ":" + std::to_string(lineNo) + ": bad particle labels for np = " +
                       std::to_string(r.particles));
    if (state != 0 && state != 1 && state != 2 && state != 3)
      throw InputError(r.interactionFile + ":" + std::to_string(lineNo) + ": contact state must be 0 to 3");
    if (state == 0) continue;
    block->i.push_back(static_cast<int>(i));
    block->j.push_back(static_cast<int>(j));
    block->state.push_back(static_cast<int>(state));
  }
  if (r.networks.empty()) throw InputError(r.interactionFile + ": no '# cumulated strain' blocks: not an LF_DEM int_ file");
  // each configuration output coincides with a data_ row: take its time (and its index as the step)
  for (ContactNetwork& c : r.networks) {
    const auto it = std::min_element(r.strain.begin(), r.strain.end(), [&](double a, double b) {
      return std::abs(a - c.strain) < std::abs(b - c.strain);
    });
    c.step = it - r.strain.begin();
    c.time = r.time[c.step];
  }
}

// The last "mu_static = X;" of the input_ file's parameter section (LF_DEM's default is 1).
void readInput(LfdemRun& r) {
  std::ifstream in(r.inputFile);
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    const auto k = line.find("mu_static");
    if (k == std::string::npos || line.find("/*") < k) continue;
    const auto eq = line.find('=', k);
    if (eq == std::string::npos) continue;
    std::string v = line.substr(eq + 1);
    v = v.substr(0, v.find(';'));
    r.mu = numberAt(v, r.inputFile, lineNo, "mu_static");
  }
}

}  // namespace

bool isLfdemOutput(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return !dataFilesIn(path).empty();
  return startsWith(fs::path(path).filename().string(), "data_");
}

LfdemRun readLfdemRun(const std::string& path) {
  LfdemRun r;
  std::error_code ec;
  fs::path data = path;
  if (fs::is_directory(path, ec)) {
    const std::vector<fs::path> files = dataFilesIn(path);
    if (files.empty()) throw InputError(path + ": no data_*.dat file (not an LF_DEM output directory)");
    if (files.size() > 1)
      throw InputError(path + ": " + std::to_string(files.size()) + " LF_DEM runs (data_ files), e.g. " +
                       files[0].filename().string() + ": give the data_ file of the one to analyse");
    data = files[0];
  } else if (!fs::exists(path, ec)) {
    throw InputError(path + ": no such file or directory");
  }
  const std::string name = data.filename().string();
  if (!startsWith(name, "data_")) throw InputError(path + ": an LF_DEM data file is named data_*.dat");
  const std::string run = name.substr(5);
  r.dataFile = data.string();
  r.interactionFile = (data.parent_path() / ("int_" + run)).string();
  const fs::path input = data.parent_path() / ("input_" + run);
  if (fs::exists(input, ec)) r.inputFile = input.string();
  readData(r);
  readInteractions(r);
  if (!r.inputFile.empty()) readInput(r);
  return r;
}

}  // namespace thicket
