#include "harness/matrix_derived.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "common/statistics.h"
#include "harness/matrix_ranking.h"

namespace gibench {

using nlohmann::json;

double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < n; ++i) {
    mx += x[i] / static_cast<double>(n);
    my += y[i] / static_cast<double>(n);
  }
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

double student_t_critical(double alpha, double degrees_of_freedom) {
  double lo = 0.0, hi = 1e3;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (stats::student_t_two_sided_p(mid, degrees_of_freedom) > alpha) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

namespace {

json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

struct MeanAndInterval {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double half_width = std::numeric_limits<double>::quiet_NaN();
};

MeanAndInterval mean_with_interval(const std::vector<double>& values) {
  MeanAndInterval out;
  if (values.empty()) return out;
  const double n = static_cast<double>(values.size());
  out.mean = 0.0;
  for (double v : values) out.mean += v / n;
  if (values.size() < 2) return out;
  double ss = 0.0;
  for (double v : values) ss += (v - out.mean) * (v - out.mean);
  out.half_width = student_t_critical(0.05, n - 1.0) * std::sqrt(ss / (n - 1.0)) / std::sqrt(n);
  return out;
}

// A checkpoint's cost: prepare + render (`total_seconds`; cells without it: the cell's
// prepare time plus the checkpoint's render time).
double checkpoint_seconds(const json& checkpoint, double prepare_seconds) {
  const auto it = checkpoint.find("total_seconds");
  if (it != checkpoint.end() && it->is_number()) return it->get<double>();
  return prepare_seconds + checkpoint["render_seconds"].get<double>();
}

double cost_seconds(const json& cell) {
  if (cell.contains("cost_seconds")) return cell["cost_seconds"].get<double>();
  return cell.value("prepare_seconds", 0.0) + cell.value("render_seconds", 0.0);
}

// Prepare + render time at which the checkpoints first reach `target` relMSE, interpolating
// log error linearly in log time between the two checkpoints around it.
double time_to_target(const json& cell, double target) {
  const double prepare = cell.value("prepare_seconds", 0.0);
  double previous_time = 0.0, previous_error = 0.0;
  bool have_previous = false;
  for (const json& c : cell["checkpoints"]) {
    const double t = checkpoint_seconds(c, prepare);
    const double e = c["metrics"]["rel_mse"].get<double>();
    if (e <= target) {
      if (!have_previous || !(previous_error > target) || t <= 0.0 || previous_time <= 0.0)
        return t;
      const double f =
          (std::log(previous_error) - std::log(target)) / (std::log(previous_error) - std::log(e));
      return std::exp(std::log(previous_time) + f * (std::log(t) - std::log(previous_time)));
    }
    previous_time = t;
    previous_error = e;
    have_previous = true;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The hosts and CPU models the given ok cells ran on. Times measured on different CPU models
// are not comparable, so a time-based comparison over them carries mixed_cpus (a report shows
// it as a warning); different hosts of one model are fine, mixed_hosts only says so. Cells
// written before cells recorded their machine count as unknown and are left out.
json machines_of(const std::vector<const json*>& cells) {
  std::set<std::string> hosts, cpus;
  for (const json* cell : cells) {
    if (cell->contains("host")) hosts.insert((*cell)["host"].get<std::string>());
    if (cell->contains("cpu")) cpus.insert((*cell)["cpu"].get<std::string>());
  }
  return {{"hosts", hosts},
          {"cpus", cpus},
          {"mixed_hosts", hosts.size() > 1},
          {"mixed_cpus", cpus.size() > 1}};
}

}  // namespace

json derive_matrix_conclusions(const MatrixConfig& config, const std::vector<json>& cells,
                               const MatrixImageLoader& load_image) {
  json per_scene = json::object();
  for (size_t s = 0; s < config.scenes.size(); ++s) {
    const std::string scene = config.scenes[s].stem().string();
    json out = {{"equal_samples", json::object()},
                {"equal_time", json::object()},
                {"time_to_target", json::object()},
                {"convergence_slope", json::object()},
                {"equal_time_machines", json::object()}};
    std::vector<const json*> scene_cells;
    for (const json& cell : cells)
      if (cell["scene_index"] == s && cell["status"] == "ok") scene_cells.push_back(&cell);
    out["machines"] = machines_of(scene_cells);
    // The scene's reference noise floor (one reference per scene; the largest, should cells
    // of a merged run name different ones, so no tie is missed).
    double noise_floor = 0.0;
    for (const json* cell : scene_cells)
      if (cell->contains("reference"))
        noise_floor = std::max(noise_floor, (*cell)["reference"].value("noise_floor_rel_mse", 0.0));
    for (size_t b = 0; b < config.budgets.size(); ++b) {
      const Budget& budget = config.budgets[b];
      std::vector<VariantCells> variants;
      std::vector<const json*> compared;
      for (const AlgorithmVariant& variant : config.variants) {
        VariantCells group{variant.label, {}};
        for (const json* cell : scene_cells)
          if ((*cell)["budget_index"] == b && (*cell)["label"] == variant.label)
            group.cells.push_back(cell);
        compared.insert(compared.end(), group.cells.begin(), group.cells.end());
        variants.push_back(std::move(group));
      }
      out[budget.kind == Budget::Kind::Samples ? "equal_samples" : "equal_time"][budget.label()] =
          rank_at_budget(budget, variants, noise_floor, load_image);
      if (budget.kind == Budget::Kind::Seconds)
        out["equal_time_machines"][budget.label()] = machines_of(compared);
    }
    for (const AlgorithmVariant& variant : config.variants) {
      // Per seed: the ok cell with the largest cost (most checkpoints) of this variant.
      std::map<uint64_t, const json*> longest;
      for (const json* cell : scene_cells) {
        if ((*cell)["label"] != variant.label) continue;
        const json*& best = longest[(*cell)["seed"].get<uint64_t>()];
        if (!best || cost_seconds(*cell) > cost_seconds(*best)) best = cell;
      }
      if (longest.empty()) continue;
      std::vector<double> slopes, times;
      for (const auto& [seed, cell] : longest) {
        const double prepare = cell->value("prepare_seconds", 0.0);
        std::vector<double> log_time, log_error;
        for (const json& c : (*cell)["checkpoints"]) {
          const double t = checkpoint_seconds(c, prepare);
          const double e = c["metrics"]["rel_mse"].get<double>();
          if (t > 0.0 && e > 0.0) {
            log_time.push_back(std::log(t));
            log_error.push_back(std::log(e));
          }
        }
        if (log_time.size() >= 3) {
          const double slope = least_squares_slope(log_time, log_error);
          if (std::isfinite(slope)) slopes.push_back(slope);
        }
        const double t = time_to_target(*cell, config.target_rel_mse);
        if (std::isfinite(t)) times.push_back(t);
      }
      const MeanAndInterval slope = mean_with_interval(slopes);
      out["convergence_slope"][variant.label] = {
          {"mean", number_or_null(slope.mean)},
          {"ci95_half_width", number_or_null(slope.half_width)},
          {"seeds", slopes.size()}};
      const MeanAndInterval target = mean_with_interval(times);
      out["time_to_target"][variant.label] = {{"target_rel_mse", config.target_rel_mse},
                                              {"mean_seconds", number_or_null(target.mean)},
                                              {"seeds_reaching_target", times.size()},
                                              {"seeds", longest.size()}};
    }
    per_scene[scene] = out;
  }
  return per_scene;
}

json derive_matrix_conclusions(const MatrixConfig& config, const std::vector<json>& cells) {
  return derive_matrix_conclusions(config, cells, MatrixImageLoader());
}

}  // namespace gibench
