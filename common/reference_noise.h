// How far above a reference's own noise an error must be before it counts as measured.
//
// A reference rendered with finite samples has a noise floor: the square of its mean
// relative standard error, the relMSE a perfect image would still show against it
// (docs/results-schema.md, `reference.noise_floor_rel_mse`). An error below
// kReferenceNoiseFactor × that floor is too close to the reference's own noise to rank:
// the matrix's derived rankings put such variants into one tie (never a win), checkpoints
// flag them (`below_reference_noise_floor`) and the report marks them (docs/report.md).
#pragma once

namespace gibench {

inline constexpr double kReferenceNoiseFactor = 10.0;

// True when `rel_mse` cannot be told apart from the reference's own noise. A closed-form or
// pinned reference with floor 0 never ties: every error against it is measured.
inline bool within_reference_noise(double rel_mse, double noise_floor_rel_mse) {
  return rel_mse < kReferenceNoiseFactor * noise_floor_rel_mse;
}

}  // namespace gibench
