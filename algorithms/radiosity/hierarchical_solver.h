// Hierarchical radiosity (Hanrahan, Salzman & Aupperle 1991, "A Rapid Hierarchical Radiosity
// Algorithm"): light is exchanged over links between nodes of the element trees at
// whatever level is accurate enough, so the number of links — and the cost — grows about
// linearly with the number of patches instead of quadratically.
//
//   Refine (their Fig. 3, with the "BF refinement" of §4): a link p ← q whose transported
//     power B·F·A exceeds ε is replaced by links from the children of the larger node, each
//     with a fresh form-factor estimate, recursively; leaves (patches) are not split. The
//     oracle uses the form factor without visibility, an upper bound, so partly hidden
//     pairs are still refined. ε is `refinement_epsilon` × the mean emitted power per patch.
//   Gather: every node collects B_p^gathered = ρ_p Σ_links F_pq B_q (their eq. 3). A link is
//     used both ways: F_qp = F_pq A_p / A_q (reciprocity), so each pair is estimated once.
//   Push-pull (their Fig. 5): gathered radiosity is pushed down to the leaves (radiosity is
//     per unit area, so a child receives its parent's gathered value unchanged) and leaf
//     radiosity E + gathered is pulled up as area-weighted means.
// One iterate() = refine with the current B, then one Jacobi gather and push-pull. The
// residual is the change Σ_patches A |ΔB| of the last iteration.
#pragma once

#include <atomic>
#include <vector>

#include "algorithms/radiosity/form_factors.h"
#include "algorithms/radiosity/radiosity_solver.h"

namespace gibench::radiosity {

class HierarchicalSolver final : public RadiositySolver {
 public:
  struct Options {
    int samples_per_link = 4;          // point pairs per link form factor
    double refinement_epsilon = 0.05;  // × the mean emitted power per patch
    int point_light_samples = 16;
    uint64_t seed = 0;
  };
  HierarchicalSolver(const SceneView& view, const PatchHierarchy& hierarchy,
                     const Options& options);

  void iterate() override;
  double residual() const override { return residual_; }
  double initial_residual() const override { return initial_residual_; }
  std::vector<Color> patch_radiosity() const override;
  std::vector<Color> patch_direct_radiosity() const override;
  nlohmann::json stats() const override;
  size_t bytes() const override;

  size_t link_count() const { return links_.size(); }

 private:
  struct Link {
    uint32_t receiver = 0, source = 0;  // receiver ← source; used both ways
    float form_factor = 0.0f;           // F_receiver,source with visibility
    float unoccluded = 0.0f;            // the same without visibility (oracle)
  };
  // What one parallel task counts while it makes links, added to the solver's totals once
  // at the task's end: a counter shared by every form-factor ray held two threads to about
  // 1.5× one in the progressive solver (docs/performance.md).
  struct TaskCounts {
    FormFactorCounters rays;
    uint64_t estimates = 0;
  };
  bool make_link(uint32_t receiver, uint32_t source, Link& out, TaskCounts& counts) const;
  void refine(const Link& link, std::vector<Link>& out, TaskCounts& counts) const;
  void add_counts(const TaskCounts& counts);
  // gathered[p] = ρ_p Σ F B over p's links, both directions.
  std::vector<Color> gather(const std::vector<Color>& source) const;
  // B of the subtree under `node`, given the radiosity pushed down from its ancestors.
  Color push_pull(uint32_t node, const Color& pushed, const std::vector<Color>& gathered,
                  const std::vector<Color>& leaf_emission, std::vector<Color>& result) const;
  std::vector<Color> pull_up(const std::vector<Color>& leaf_values) const;

  const SceneView& view_;
  const PatchHierarchy& hierarchy_;
  Options options_;
  double epsilon_power_ = 0.0;
  std::vector<Link> links_;
  std::vector<Color> radiosity_;        // per element, from the last push-pull
  std::vector<Color> emitted_;          // per element: E, pulled up as area means
  std::vector<Color> leaf_emission_;    // per element: E + light reflected from point lights
  std::vector<Color> point_reflected_;  // per patch: ρ·(point-light irradiance)
  double initial_residual_ = 0.0, residual_ = 0.0;
  uint64_t iterations_ = 0, refined_links_ = 0;
  FormFactorCounters counters_;
  std::atomic<uint64_t> estimates_{0};
};

}  // namespace gibench::radiosity
