#include "engine/physics/forces.h"
#include "engine/core/parallel.h"


#include "engine/core/dofs.h"
#include "engine/physics/hydro.h"
#include "kernels/friction.h"
#include "kernels/rolling.h"

namespace thicket {

void pairWrenches(const PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                  const Model& m, WrenchBuffer& cc, WrenchBuffer& rc) {
  cc.resize(p.size());
  rc.resize(p.size());
  const Mat3 E = unitShearStrain();
  const Vec3 w = unitShearVorticity();
  parallelFor(0, p.size(), 512, [&](const IndexRange& r) {
    for (int k = r.begin(); k != r.end(); ++k) {
      const int i = p.list.first[k], j = p.list.second[k];
      const Vec3& n = p.normal[k];
      lub::PairWrench c{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
      lub::PairWrench h = c;
      if (p.kind[k] == PairKind::kLubrication) {
        h = lub::strainWrench(p.scalars[k], p.factors[k], n, E, m.tangential());
      } else if (p.kind[k] == PairKind::kContact) {
        c.Fi = p.contactForce[k];  // the pair kernel's (kernels/contact_force.h)
        c.Fj = -c.Fi;
        if (p.state[k] >= contact::kLocked) friction::contactTorques(n, a[i], a[j], p.tangential[k], c.Ti, c.Tj);
        if (!p.rolling.empty() && p.state[k] >= contact::kLocked) {  // rolling friction: torques alone
          Vec3 ti, tj;
          rolling::rollingTorques(n, a[i], a[j], p.rolling[k], ti, tj);
          c.Ti += ti;
          c.Tj += tj;
        }
        // -R^d U_inf with total affine velocities of i and of j's image (docs/physics.md §3.6); an implicit spring
        // (kernels/contact.h) resists the total motion in the same way, with these torques exactly
        const Vec3 uj = unitAffineVelocity(x[j]) + Vec3(p.zOffset[k] * box.lz, 0, 0);
        const Vec3 fd = contact::dashpotForceOnI(pairResistance(p, k, a, m), n, unitAffineVelocity(x[i]), w, uj, w);
        h.Fi = fd;
        h.Fj = -fd;
        if (m.tangential() || m.friction) {  // c_t > 0: contact-point torque approximation
          h.Ti = a[i] * n.cross(fd);
          h.Tj = a[j] * n.cross(fd);
        }
      }
      if (!p.repulsion.empty() && p.repulsion[k] != 0.0) {  // a rate-independent force: the contact column
        c.Fi -= p.repulsion[k] * n;
        c.Fj += p.repulsion[k] * n;
      }
      cc.pair[k] = c;
      rc.pair[k] = h;
    }
  });
}

template <int D>
void gatherRightHandSide(const PairSet& p, const WrenchBuffer& w, int n, double* rhs) {
  parallelFor(0, n, 512, [&](const IndexRange& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      Vec3 f = Vec3::Zero(), t = Vec3::Zero();
      for (int s = p.list.touchStart[i]; s < p.list.touchStart[i + 1]; ++s) {
        const int k = p.list.touch[s];
        const auto& pw = w.pair[k];
        if (p.list.first[k] == i) {
          f += pw.Fi;
          t += pw.Ti;
        } else {
          f += pw.Fj;
          t += pw.Tj;
        }
      }
      Dofs<D>::put(rhs + D * i, f, t);
    }
  });
}

template void gatherRightHandSide<3>(const PairSet&, const WrenchBuffer&, int, double*);
template void gatherRightHandSide<6>(const PairSet&, const WrenchBuffer&, int, double*);

}  // namespace thicket
