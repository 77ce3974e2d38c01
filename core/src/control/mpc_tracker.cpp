// Explicit instantiation of the default-horizon tracker: compiles the template under the core
// warning set once, and gives the default tracker a home in irbl_core.
#include "irbl/control/mpc_tracker.hpp"

namespace irbl::control {
template class MpcAxisQp<cap::kMpcHorizon>;
template class MpcTracker<cap::kMpcHorizon>;
}  // namespace irbl::control
