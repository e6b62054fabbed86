// What the renderer needs from a radiosity solver, whichever method it uses: one pass of
// work at a time (progressive rendering), the per-patch solution, and how far it is from
// converged.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "common/math.h"

namespace gibench::radiosity {

class RadiositySolver {
 public:
  virtual ~RadiositySolver() = default;

  // One pass of solver work: a batch of shooting steps or one iteration.
  virtual void iterate() = 0;
  // The solver's own measure of the light not yet accounted for (power, summed over the
  // colour channels); it falls towards 0 as the solution converges.
  virtual double residual() const = 0;
  // residual() before the first pass, the scale for a relative residual.
  virtual double initial_residual() const = 0;

  // Radiosity B per patch as displayed (with the ambient term where the solver offers one).
  virtual std::vector<Color> patch_radiosity() const = 0;
  // The part of B that is reflected light straight from the emitters and point lights.
  virtual std::vector<Color> patch_direct_radiosity() const = 0;

  virtual nlohmann::json stats() const = 0;
  virtual size_t bytes() const = 0;
};

}  // namespace gibench::radiosity
