// The packing generator's limits, shared by the generator and the scene validator.
#pragma once

namespace thicket {

// Largest fractions the generator accepts (below random close packing of the 1:1.4 mixtures, about 0.84
// in 2D and 0.64 in 3D). Up to the direct limits a random placement is relaxed at once; above them it is
// compressed from there.
constexpr double kMaxPhi2D = 0.835, kMaxPhi3D = 0.635;
constexpr double kDirectPhi2D = 0.80, kDirectPhi3D = 0.60;
constexpr int kMaxGeneratedParticles = 200000;  // the cost-against-N study goes to 128 000 disks

}  // namespace thicket
