#pragma once
// Reference MVIE with NLopt (offline/tests only: NLopt allocates). Same formulation as
// irbl::geom::mvie (max sum log L_jj s.t. ||L^T n_i|| + n_i . c <= d_i over the 9 entries of
// (c, L lower-triangular)), solved by SLSQP from a Chebyshev ball that NLopt also computes
// (SLSQP on max r s.t. n_i . x + r <= d_i), so it shares no code with the core solver.
#include <span>

#include "irbl/geometry/ellipsoid.hpp"
#include "irbl/geometry/halfspace.hpp"

namespace irbl::reference {

struct MvieNloptResult {
  geom::Ellipsoid ellipsoid;
  bool ok = false;         ///< NLopt reported success and the result is inscribed (tol 1e-7)
  int nlopt_code = 0;      ///< nlopt::result of the MVIE solve
  int evaluations = 0;
};

/// xtol_rel is NLopt's relative tolerance on the parameters.
MvieNloptResult mvie_nlopt(std::span<const geom::HalfSpace> faces, double xtol_rel = 1e-10, int max_eval = 4000);

}  // namespace irbl::reference
