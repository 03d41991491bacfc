#include "engine/run/run.h"

#include <cstdio>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/run/loop_state.h"
#include "engine/config/config.h"
#include "engine/config/defaults.h"
#include "engine/packing/packing_generator.h"
#include "engine/files/packing_io.h"
#include "engine/files/run_lock.h"
#include "engine/run/run_loop.h"
#include "engine/packing/spatial_order.h"

namespace thicket {
namespace fs = std::filesystem;

namespace {

void agree(const Scene& s, const std::string& key, bool same, const std::string& fileValue) {
  if (s.given.count(key) && !same)
    throw InputError(s.locate(key) + ": key '" + key + "' disagrees with the configuration file (" + fileValue +
                     "); leave it out or make it agree");
}

Packing importPacking(Scene& s) {
  fs::path path = s.configuration;
  if (path.is_relative() && s.source != "(defaults)") path = fs::path(s.source).parent_path() / path;
  Packing p = readPacking(path.string());
  const double rmin = *std::min_element(p.radius.begin(), p.radius.end());
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  agree(s, "system.dimension", s.dimension == p.dimension, "dimension " + std::to_string(p.dimension));
  agree(s, "system.n", s.n == p.size(), "n = " + std::to_string(p.size()));
  agree(s, "system.phi", std::abs(s.phi - p.fraction()) < 1e-4, "phi = " + std::to_string(p.fraction()));
  agree(s, "system.size_ratio", std::abs(s.size_ratio - rmax / rmin) < 1e-6,
        "size ratio " + std::to_string(rmax / rmin));
  int i = -1, j = -1;
  const double worst = largestOverlap(p, &i, &j);
  int z;
  if (i >= 0 && p.box.separation(p.position[i], p.position[j], z).norm() < 1e-9 * p.radius[i])
    throw InputError(path.string() + ": particles " + std::to_string(i) + " and " + std::to_string(j) +
                     " (0-based, in file order) are at the same position: a duplicated particle");
  if (worst > s.overlap_tolerance)
    throw InputError(path.string() + ": particles overlap by " + std::to_string(worst) +
                     " (units of the mean radius), more than system.overlap_tolerance = " +
                     std::to_string(s.overlap_tolerance));
  s.dimension = p.dimension;
  s.n = p.size();
  s.phi = p.fraction();
  s.size_ratio = rmax / rmin;
  s.configuration = fs::absolute(path).lexically_normal().string();
  return p;
}

void prepareOutputDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output directory (" + ec.message() + ")");
  if (access(dir.c_str(), W_OK) != 0)
    throw InputError(dir + ": the output directory is not writable (" + std::strerror(errno) + ")");
}

}  // namespace

Packing preparePacking(Scene& s) {
  if (!s.configuration.empty()) return importPacking(s);
  PackingRequest q;
  q.dimension = static_cast<int>(s.dimension);
  q.n = static_cast<int>(s.n);
  q.phi = s.phi;
  q.sizeRatio = s.size_ratio;
  q.numberMixing = s.mixing == Mixing::kNumber;
  q.numberFractionLarge = s.number_fraction_large;
  q.seed = static_cast<std::uint64_t>(s.seed);
  return generatePacking(q);
}

ChiWeights chiWeightsOf(const Scene& s) {
  ChiWeights w;
  const int d = static_cast<int>(s.dimension);
  w.alpha = s.alpha > 0 ? s.alpha : 1.0 / (2 * d);
  if (s.beta > 0) {
    w.beta = s.beta;
  } else {
    fs::path path = s.jamming_table;
    if (!path.empty() && path.is_relative() && s.source != "(defaults)") path = fs::path(s.source).parent_path() / path;
    const JammingTable t = path.empty() ? JammingTable::builtIn() : JammingTable::read(path.string());
    w.beta = 1.0 / t.contactNumber(d, s.friction.mu);
  }
  w.rolling = s.rolling_weight;
  return w;
}

Model modelOf(const Scene& s) {
  Model m;
  m.lubrication = s.model;
  m.maxGap = s.max_gap;
  m.delta = s.regularization;
  m.drag = s.drag;
  m.kn = s.kn * (s.kn_scaling == KnScaling::kStress ? s.stress : 1.0);
  m.relaxationTime = s.relaxation_time;
  m.friction = s.friction.mu > 0;
  m.frictionLaw = s.friction;  // law, cap and coefficients as the key table set them
  m.frictionLaw.kt = s.kt_ratio * m.kn;
  m.frictionLaw.f0 = 1.0;  // the critical load is the internal force unit
  m.repulsion = s.repulsion;
  m.rolling = s.rolling;
  m.krRatio = s.kr_ratio;
  m.einstein = s.einstein;
  m.rotationalYH = s.rotational_stresslet == RotationalStresslet::kYH;
  return m;
}

int runScene(Scene s, const RunOptions& o) {
  Packing p = o.resume ? o.resume->dyn.packing : preparePacking(s);
  // neighbours in space become neighbours in memory (S3 1.19-1.42x, S2 0.96-1.22x at 2 threads;
  // docs/performance.md); a resumed run keeps its checkpoint's order, and outputs are in input order either way
  if (!o.resume && s.particle_order == ParticleOrder::kSpatial) p = inSpatialOrder(std::move(p));
  // The minimum image must be unique: every box length above twice the largest pair-list reach.
  const double amax = *std::max_element(p.radius.begin(), p.radius.end());
  const double cut = (2.0 + s.max_gap) * amax;
  double lmin = std::min(p.box.lx, p.box.lz);
  if (p.dimension == 3) lmin = std::min(lmin, p.box.ly);
  if (lmin <= 2 * cut)
    throw InputError(s.locate("system.n") + ": the box (" + std::to_string(lmin) +
                     " a) is too small for the pair cutoff " + std::to_string(cut) + " a: use more particles");
  resolveDefaults(s);  // again: an imported packing may have set system.dimension
  // The pair list's reach must stay below half the box: a skin the user gave that does not fit is an error;
  // the default skin shrinks to fit (the resolved scene says so).
  const double skinFits = 0.999 * (0.5 * lmin - cut);
  if (s.pair_skin > skinFits) {
    if (s.given.count("run.pair_skin"))
      throw InputError(s.locate("run.pair_skin") + ": " + std::to_string(s.pair_skin) + " a does not fit the box (at most " +
                       std::to_string(skinFits) + " a with " + std::to_string(p.size()) + " particles): use a smaller skin or more particles");
    s.pair_skin = skinFits;
  }
  const ChiWeights weights = chiWeightsOf(s);  // reads the jamming table: bad input stops here
  if (!o.resume && !o.overwrite && fs::exists(fs::path(o.outDir) / "rheo.h5"))
    throw InputError(o.outDir + ": holds an earlier run (rheo.h5): continue it with --resume " + o.outDir +
                     ", choose another --out, or pass --overwrite");
  prepareOutputDir(o.outDir);
  const RunLock lock(o.outDir);  // held while the run writes: repair leaves a live run's files alone
  if (!o.resume)  // --overwrite: nothing of the earlier run may pass for part of this one
    for (const char* f : {"rheo.h5", "traj.h5", "rigidity.h5", "checkpoint.h5", "summary.json", "timing.txt"})
      fs::remove(fs::path(o.outDir) / f);
  const Model m = modelOf(s);
  if (m.friction && m.rolling.on() && m.rolling.cap == rolling::Cap::kLfdem && m.frictionLaw.law == friction::Law::kCriticalLoad)
    std::fprintf(stderr, "note: contact.rolling_cap = \"lfdem\" (the lfdem preset's): under the critical load law the rolling "
                         "springs are uncapped, as in LF_DEM HEAD, and eta_r depends on the step; \"load\" caps them "
                         "(docs/models.md)\n");
  return p.dimension == 2 ? runLoop<3>(s, std::move(p), m, weights, o) : runLoop<6>(s, std::move(p), m, weights, o);
}

}  // namespace thicket
