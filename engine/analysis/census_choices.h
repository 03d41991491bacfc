// The two choices of the contact census, as the scene keys analysis.z_average and analysis.labels name
// them (the key table's words follow the enumerators).
#pragma once

namespace thicket {

// Over which particles Z, Z_L and Z_NL are averaged (docs/analysis.md §2). All three are computed at every record;
// the chosen one feeds chi and the summary.
//   all:         every particle, rattlers included (Z = 2 N_contacts / N, LF_DEM's "contact number");
//   contacting:  the particles with at least one contact ("Znet" of the paper group's analysis codes);
//   non_rattler: the particles left after iteratively removing those with fewer than rattlerContacts
//                contacts (any class), and the contacts among them (the backbone jamming counts refer to).
enum class ZAverage { kAll = 0, kContacting = 1, kNonRattler = 2 };
constexpr int kZAverages = 3;

// Which contact labels the census and the pebble game read (analysis.labels, docs/analysis.md §1):
//   law:          the state the friction law gave each contact at that step (the default);
//   lfdem_output: LF_DEM's output files' labels: each sliding contact relabelled by applying the law once
//                 more to its capped spring force (friction::reappliedState).
enum class ContactLabels { kLaw = 0, kLfdemOutput = 1 };

}  // namespace thicket
