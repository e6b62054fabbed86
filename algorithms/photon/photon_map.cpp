#include "algorithms/photon/photon_map.h"

#include <nanoflann.hpp>

#include "common/bsdf.h"

namespace gibench {

namespace {

// nanoflann's dataset interface over the photon array.
struct PhotonCloud {
  const std::vector<Photon>* photons;
  size_t kdtree_get_point_count() const { return photons->size(); }
  float kdtree_get_pt(size_t index, size_t dimension) const {
    return (*photons)[index].position[dimension];
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;  // let nanoflann compute it
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PhotonCloud>,
                                                   PhotonCloud, 3, uint32_t>;

// k nearest within a radius: nanoflann prunes by worstDist(), so starting the worst
// distance at r² (instead of +∞) makes the tree skip everything outside the radius. The
// candidates are kept in a max-heap on distance, O(log k) per candidate where a sorted
// insertion would cost O(k).
class BoundedNearest {
 public:
  using DistanceType = float;
  using IndexType = uint32_t;
  BoundedNearest(size_t capacity, float radius2, uint32_t* index, float* distance2)
      : capacity_(capacity), radius2_(radius2), index_(index), distance2_(distance2) {}
  size_t size() const { return count_; }
  bool full() const { return count_ == capacity_; }
  float worstDist() const { return full() ? distance2_[0] : radius2_; }
  bool addPoint(float distance2, uint32_t index) {
    if (!(distance2 < worstDist())) return true;
    size_t i;
    if (full()) {
      // Replace the root (the farthest) and sift the new candidate down.
      i = 0;
      for (;;) {
        const size_t left = 2 * i + 1, right = left + 1;
        size_t largest = i;
        float largest_distance = distance2;
        if (left < count_ && distance2_[left] > largest_distance) {
          largest = left;
          largest_distance = distance2_[left];
        }
        if (right < count_ && distance2_[right] > largest_distance) largest = right;
        if (largest == i) break;
        distance2_[i] = distance2_[largest];
        index_[i] = index_[largest];
        i = largest;
      }
    } else {
      // Append and sift up.
      i = count_++;
      while (i > 0 && distance2_[(i - 1) / 2] < distance2) {
        distance2_[i] = distance2_[(i - 1) / 2];
        index_[i] = index_[(i - 1) / 2];
        i = (i - 1) / 2;
      }
    }
    distance2_[i] = distance2;
    index_[i] = index;
    return true;
  }

 private:
  size_t capacity_, count_ = 0;
  float radius2_;
  uint32_t* index_;
  float* distance2_;
};

// Every photon within a radius, handed straight to a callback: no result vector.
class RadiusVisitor {
 public:
  using DistanceType = float;
  using IndexType = uint32_t;
  RadiusVisitor(float radius2, const std::vector<Photon>& photons,
                void (*visit)(void*, const Photon&, float), void* context)
      : radius2_(radius2), photons_(photons), visit_(visit), context_(context) {}
  size_t size() const { return 0; }
  bool full() const { return true; }
  float worstDist() const { return radius2_; }
  bool addPoint(float distance2, uint32_t index) {
    if (distance2 < radius2_) visit_(context_, photons_[index], distance2);
    return true;
  }

 private:
  float radius2_;
  const std::vector<Photon>& photons_;
  void (*visit_)(void*, const Photon&, float);
  void* context_;
};

}  // namespace

struct PhotonMap::Tree {
  PhotonCloud cloud;
  KdTree index;
  explicit Tree(const std::vector<Photon>& photons)
      : cloud{&photons}, index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

PhotonMap::PhotonMap(std::vector<Photon> photons) : photons_(std::move(photons)) {
  // nanoflann's build is sequential and depends only on the photon order, so the tree (and
  // every query's visiting order) is the same for any thread count.
  tree_ = std::make_unique<Tree>(photons_);
  // Store the photons in the tree's leaf order and make its index the identity: the tree
  // only refers to ranges of that index and to coordinates, so it stays valid, and a leaf's
  // photons become contiguous in memory instead of scattered over the whole array (the
  // queries were bound by those cache misses).
  std::vector<uint32_t>& order = tree_->index.vAcc;
  std::vector<Photon> sorted(photons_.size());
  for (size_t i = 0; i < order.size(); ++i) {
    sorted[i] = photons_[order[i]];
    order[i] = static_cast<uint32_t>(i);
  }
  photons_ = std::move(sorted);
}

PhotonMap::~PhotonMap() = default;

size_t PhotonMap::bytes() const {
  return photons_.size() * sizeof(Photon) + tree_->index.usedMemory(tree_->index);
}

size_t PhotonMap::nearest(const vec3& p, size_t k, float max_radius,
                          NearestScratch& scratch) const {
  if (photons_.empty() || k == 0) return 0;
  scratch.index.resize(k);
  scratch.distance2.resize(k);
  BoundedNearest result(k, max_radius * max_radius, scratch.index.data(), scratch.distance2.data());
  const float query[3] = {p.x, p.y, p.z};
  tree_->index.findNeighbors(result, query, nanoflann::SearchParams());
  return result.size();
}

void PhotonMap::for_each_within_impl(const vec3& p, float radius,
                                     void (*visit)(void*, const Photon&, float),
                                     void* context) const {
  if (photons_.empty()) return;
  RadiusVisitor result(radius * radius, photons_, visit, context);
  const float query[3] = {p.x, p.y, p.z};
  tree_->index.findNeighbors(result, query, nanoflann::SearchParams());
}

Color photon_reflection_weight(const SurfaceHit& hit, const vec3& wo, const vec3& wi) {
  const Color f = bsdf_evaluate(hit, wo, wi);
  if (is_black(f)) return Color(0.0f);
  const float cos_geometric = std::fabs(glm::dot(wi, hit.geometric_normal));
  if (!(cos_geometric > 0.0f)) return Color(0.0f);
  return f * (std::fabs(glm::dot(wi, hit.shading_normal)) / cos_geometric);
}

Color PhotonMap::radiance_estimate(const SurfaceHit& hit, const vec3& wo,
                                   const EstimateSettings& settings,
                                   NearestScratch& scratch) const {
  const size_t found = nearest(hit.position, settings.k, settings.max_radius, scratch);
  if (found == 0) return Color(0.0f);
  // The heap's root is the farthest of the k found (nearest() leaves them as a heap).
  const float radius = found == settings.k ? std::sqrt(scratch.distance2[0]) : settings.max_radius;
  if (!(radius > 0.0f)) return Color(0.0f);
  Color sum(0.0f);
  for (size_t i = 0; i < found; ++i) {
    const Photon& photon = photons_[scratch.index[i]];
    if ((photon_path_bit(photon.path_type()) & settings.paths) == 0) continue;
    float weight = 1.0f;
    if (settings.filter == PhotonFilter::Cone)
      weight = std::max(0.0f, 1.0f - std::sqrt(scratch.distance2[i]) / radius);
    sum += photon_reflection_weight(hit, wo, photon.incident_direction()) * photon.flux() * weight;
  }
  const float normalisation = settings.filter == PhotonFilter::Cone ? 1.0f / 3.0f : 1.0f;
  return sum / (normalisation * kPi * radius * radius);
}

}  // namespace gibench
