#include "algorithms/radiosity/hierarchical_solver.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "common/tile_renderer.h"

namespace gibench::radiosity {

namespace {

constexpr uint64_t kLinkStream = 0x4c4b;  // point pairs of a link's form factor
// Refinement runs in blocks of consecutive links, each block's links refined into its own
// list and the lists joined in block order: the refined list (and every form-factor sample,
// keyed by its node pair) is then the same for any thread count and any block size.
// Refining one link costs anything from nothing (kept) to thousands of form factors (split
// many levels deep), so a block holds at most kLinksPerTask links and is small enough for
// at least kRefineTasks blocks where there are that many links: with fixed 256-link blocks,
// the second iteration on cornell-box (1,841 links refined to 24,379) had 8 blocks of very
// unequal cost.
constexpr size_t kLinksPerTask = 256;
constexpr size_t kRefineTasks = 512;

double channel_sum(const Color& c) {
  return static_cast<double>(c.r) + static_cast<double>(c.g) + static_cast<double>(c.b);
}

// Whether some point of `to` lies strictly on the side of planar `from` that it faces: if
// not, the form factor is exactly 0 and no link is needed. Spheres are not tested (true).
bool may_face(const PatchHierarchy& h, const Element& from, const Element& to) {
  const Surface& s = h.surfaces()[from.surface];
  if (s.kind != Surface::Kind::Triangle) return true;
  const vec3 n = from.side == 0 ? s.normal : -s.normal;
  const Surface& t = h.surfaces()[to.surface];
  if (t.kind == Surface::Kind::Sphere) return glm::dot(n, t.center - from.corner[0]) + t.radius > 0;
  for (const vec3& v : to.corner)
    if (glm::dot(n, v - from.corner[0]) > 0.0f) return true;
  return false;
}

}  // namespace

HierarchicalSolver::HierarchicalSolver(const SceneView& view, const PatchHierarchy& hierarchy,
                                       const Options& options)
    : view_(view), hierarchy_(hierarchy), options_(options) {
  const size_t nodes = hierarchy.elements().size();
  point_reflected_ = reflected_point_light_radiosity(view, hierarchy, options.point_light_samples,
                                                     options.seed, counters_);
  std::vector<Color> leaf_emitted(nodes, Color(0.0f));
  leaf_emission_.assign(nodes, Color(0.0f));
  for (size_t p = 0; p < hierarchy.patch_count(); ++p) {
    const uint32_t e = hierarchy.patch_element(p);
    leaf_emitted[e] = hierarchy.patch_emission(p);
    leaf_emission_[e] = leaf_emitted[e] + point_reflected_[p];
    initial_residual_ +=
        channel_sum(leaf_emission_[e]) * static_cast<double>(hierarchy.patch_area(p));
  }
  emitted_ = pull_up(leaf_emitted);
  radiosity_ = pull_up(leaf_emission_);
  residual_ = initial_residual_;
  epsilon_power_ = options.refinement_epsilon * initial_residual_ /
                   static_cast<double>(std::max<size_t>(hierarchy.patch_count(), 1));

  // Initial links between every pair of roots that may see each other (one link per
  // unordered pair, used both ways; a sphere's concave inside also sees itself).
  const std::vector<uint32_t> roots = hierarchy.all_roots();
  std::vector<std::vector<Link>> per_root(roots.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, roots.size(), 1),
                    [&](const tbb::blocked_range<size_t>& r) {
                      FlushDenormalsGuard guard;
                      TaskCounts counts;
                      for (size_t i = r.begin(); i != r.end(); ++i)
                        for (size_t j = i; j < roots.size(); ++j) {
                          Link link;
                          if (make_link(roots[i], roots[j], link, counts))
                            per_root[i].push_back(link);
                        }
                      add_counts(counts);
                    });
  for (const auto& links : per_root) links_.insert(links_.end(), links.begin(), links.end());
}

void HierarchicalSolver::add_counts(const TaskCounts& counts) {
  counters_.rays.fetch_add(counts.rays.rays.load(), std::memory_order_relaxed);
  counters_.unlocated_hits.fetch_add(counts.rays.unlocated_hits.load(), std::memory_order_relaxed);
  estimates_.fetch_add(counts.estimates, std::memory_order_relaxed);
}

bool HierarchicalSolver::make_link(uint32_t receiver, uint32_t source, Link& out,
                                   TaskCounts& counts) const {
  const Element& p = hierarchy_.element(receiver);
  const Element& q = hierarchy_.element(source);
  if (receiver == source && hierarchy_.surfaces()[p.surface].kind == Surface::Kind::Triangle)
    return false;
  if (!may_face(hierarchy_, p, q) || !may_face(hierarchy_, q, p)) return false;
  Sampler sampler(options_.seed, receiver, source, kLinkStream);
  const PairFormFactor f = estimate_pair_form_factor(
      view_, hierarchy_, p, q, options_.samples_per_link, sampler, counts.rays);
  ++counts.estimates;
  out = {receiver, source, f.with_visibility, f.unoccluded};
  return true;
}

void HierarchicalSolver::refine(const Link& link, std::vector<Link>& out,
                                TaskCounts& counts) const {
  const Element& p = hierarchy_.element(link.receiver);
  const Element& q = hierarchy_.element(link.source);
  // BF refinement (Hanrahan et al. §4): the power this link can carry either way,
  // F_pq A_p max(B_p, B_q), using the visibility-free form factor as an upper bound.
  const double carried =
      static_cast<double>(link.unoccluded) * static_cast<double>(p.area) *
      std::max(channel_sum(radiosity_[link.source]), channel_sum(radiosity_[link.receiver]));
  const bool p_splits = p.first_child >= 0, q_splits = q.first_child >= 0;
  if (carried <= epsilon_power_ || (!p_splits && !q_splits)) {
    out.push_back(link);
    return;
  }
  // Split the larger node (a self-link splits into the children's pairs).
  const bool split_receiver = p_splits && (!q_splits || p.area >= q.area);
  const uint32_t split = split_receiver ? link.receiver : link.source;
  const uint32_t first = static_cast<uint32_t>(hierarchy_.element(split).first_child);
  for (uint32_t c = 0; c < 4; ++c) {
    if (link.receiver == link.source) {
      for (uint32_t d = c; d < 4; ++d) {
        Link child;
        if (make_link(first + c, first + d, child, counts)) refine(child, out, counts);
      }
      continue;
    }
    Link child;
    const bool made = split_receiver ? make_link(first + c, link.source, child, counts)
                                     : make_link(link.receiver, first + c, child, counts);
    if (made) refine(child, out, counts);
  }
}

std::vector<Color> HierarchicalSolver::gather(const std::vector<Color>& source) const {
  std::vector<Color> gathered(source.size(), Color(0.0f));
  for (const Link& link : links_) {
    const Element& p = hierarchy_.element(link.receiver);
    const Element& q = hierarchy_.element(link.source);
    const Color rho_p = hierarchy_.surfaces()[p.surface].albedo;
    gathered[link.receiver] += rho_p * link.form_factor * source[link.source];
    if (link.receiver == link.source) continue;
    const Color rho_q = hierarchy_.surfaces()[q.surface].albedo;
    // F_qp = F_pq A_p / A_q (reciprocity).
    gathered[link.source] += rho_q * (link.form_factor * p.area / q.area) * source[link.receiver];
  }
  return gathered;
}

Color HierarchicalSolver::push_pull(uint32_t node, const Color& pushed,
                                    const std::vector<Color>& gathered,
                                    const std::vector<Color>& leaf_emission,
                                    std::vector<Color>& result) const {
  const Element& e = hierarchy_.element(node);
  const Color down = pushed + gathered[node];
  Color up(0.0f);
  if (e.first_child < 0) {
    up = leaf_emission[node] + down;
  } else {
    for (uint32_t c = 0; c < 4; ++c) {
      const uint32_t child = static_cast<uint32_t>(e.first_child) + c;
      up += (hierarchy_.element(child).area / e.area) *
            push_pull(child, down, gathered, leaf_emission, result);
    }
  }
  result[node] = up;
  return up;
}

std::vector<Color> HierarchicalSolver::pull_up(const std::vector<Color>& leaf_values) const {
  std::vector<Color> result(leaf_values.size(), Color(0.0f));
  const std::vector<Color> nothing(leaf_values.size(), Color(0.0f));
  for (uint32_t root : hierarchy_.all_roots())
    push_pull(root, Color(0.0f), nothing, leaf_values, result);
  return result;
}

void HierarchicalSolver::iterate() {
  // Refine with the current radiosity (see kRefineTasks for the blocks).
  const size_t per_task = std::clamp<size_t>(links_.size() / kRefineTasks, 1, kLinksPerTask);
  const size_t blocks = (links_.size() + per_task - 1) / per_task;
  std::vector<std::vector<Link>> refined(blocks);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks, 1),
                    [&](const tbb::blocked_range<size_t>& r) {
                      FlushDenormalsGuard guard;
                      TaskCounts counts;
                      for (size_t b = r.begin(); b != r.end(); ++b) {
                        const size_t end = std::min(links_.size(), (b + 1) * per_task);
                        for (size_t l = b * per_task; l < end; ++l)
                          refine(links_[l], refined[b], counts);
                      }
                      add_counts(counts);
                    });
  std::vector<Link> next;
  for (const auto& block : refined) next.insert(next.end(), block.begin(), block.end());
  refined_links_ += next.size() > links_.size() ? next.size() - links_.size() : 0;
  links_ = std::move(next);

  const std::vector<Color> gathered = gather(radiosity_);
  std::vector<Color> updated(radiosity_.size(), Color(0.0f));
  const std::vector<uint32_t> roots = hierarchy_.all_roots();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, roots.size(), 1),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i)
                        push_pull(roots[i], Color(0.0f), gathered, leaf_emission_, updated);
                    });
  residual_ = 0.0;
  for (size_t p = 0; p < hierarchy_.patch_count(); ++p) {
    const uint32_t e = hierarchy_.patch_element(p);
    residual_ += channel_sum(glm::abs(updated[e] - radiosity_[e])) *
                 static_cast<double>(hierarchy_.patch_area(p));
  }
  radiosity_ = std::move(updated);
  ++iterations_;
}

std::vector<Color> HierarchicalSolver::patch_radiosity() const {
  std::vector<Color> out(hierarchy_.patch_count());
  for (size_t p = 0; p < out.size(); ++p) out[p] = radiosity_[hierarchy_.patch_element(p)];
  return out;
}

std::vector<Color> HierarchicalSolver::patch_direct_radiosity() const {
  // One gather from the emitters alone, pushed down: light that reached each patch straight
  // from an emitter over the current links, plus the point lights' share.
  const std::vector<Color> gathered = gather(emitted_);
  const std::vector<Color> none(radiosity_.size(), Color(0.0f));
  std::vector<Color> pushed(radiosity_.size(), Color(0.0f));
  for (uint32_t root : hierarchy_.all_roots()) push_pull(root, Color(0.0f), gathered, none, pushed);
  std::vector<Color> out(hierarchy_.patch_count());
  for (size_t p = 0; p < out.size(); ++p)
    out[p] = pushed[hierarchy_.patch_element(p)] + point_reflected_[p];
  return out;
}

nlohmann::json HierarchicalSolver::stats() const {
  return {{"iterations", iterations_},
          {"links", links_.size()},
          {"links_added_by_refinement", refined_links_},
          {"form_factor_estimates", estimates_.load()},
          {"samples_per_link", options_.samples_per_link},
          {"refinement_epsilon", options_.refinement_epsilon},
          {"visibility_rays", counters_.rays.load()}};
}

size_t HierarchicalSolver::bytes() const {
  return links_.capacity() * sizeof(Link) +
         (radiosity_.capacity() + emitted_.capacity() + leaf_emission_.capacity() +
          point_reflected_.capacity()) *
             sizeof(Color);
}

}  // namespace gibench::radiosity
