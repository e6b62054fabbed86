#include "algorithms/mlt/path_depth_distribution.h"

#include <algorithm>
#include <cmath>

namespace gibench {

PathDepthDistribution::PathDepthDistribution(std::vector<double> luminance, int64_t max_bounces)
    : max_bounces_(max_bounces), pilot_share_(0.0) {
  if (max_bounces >= 0 && luminance.size() > static_cast<size_t>(max_bounces) + 1)
    luminance.resize(static_cast<size_t>(max_bounces) + 1);
  while (!luminance.empty() && !(luminance.back() > 0.0)) luminance.pop_back();
  double total = 0.0;
  for (double& l : luminance) {
    l = l > 0.0 ? l : 0.0;
    total += l;
    l = total;
  }
  if (total > 0.0) {
    pilot_share_ = 1.0 - kFloorShare;
    for (double& c : luminance) c /= total;
    luminance.back() = 1.0;
    cdf_ = std::move(luminance);
  }
}

double PathDepthDistribution::floor_probability(int64_t depth) const {
  if (max_bounces_ >= 0) return 1.0 / static_cast<double>(max_bounces_ + 1);
  return (1.0 - kUnlimitedRatio) * std::pow(kUnlimitedRatio, static_cast<double>(depth));
}

double PathDepthDistribution::probability(int64_t depth) const {
  if (depth < 0 || (max_bounces_ >= 0 && depth > max_bounces_)) return 0.0;
  double pilot = 0.0;
  if (depth < pilot_depths()) {
    const size_t d = static_cast<size_t>(depth);
    pilot = cdf_[d] - (d ? cdf_[d - 1] : 0.0);
  }
  return pilot_share_ * pilot + (1.0 - pilot_share_) * floor_probability(depth);
}

PathDepthDistribution::Choice PathDepthDistribution::sample(float u_float) const {
  const double u = static_cast<double>(u_float);
  Choice choice;
  if (u < pilot_share_) {
    const double v = u / pilot_share_;
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), v);
    choice.depth = std::min<int64_t>(it - cdf_.begin(), pilot_depths() - 1);
  } else {
    const double v = std::min((u - pilot_share_) / (1.0 - pilot_share_), 1.0 - 0x1p-53);
    if (max_bounces_ >= 0) {
      choice.depth =
          std::min(static_cast<int64_t>(v * static_cast<double>(max_bounces_ + 1)), max_bounces_);
    } else {
      // The inverse of the geometric distribution's CDF 1 − r^(d+1).
      choice.depth = static_cast<int64_t>(std::log1p(-v) / std::log(kUnlimitedRatio));
    }
  }
  choice.probability = probability(choice.depth);
  return choice;
}

}  // namespace gibench
