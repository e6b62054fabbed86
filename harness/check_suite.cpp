#include "harness/check_suite.h"

#include <algorithm>
#include <set>

#include "algorithms/registry.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/nearest_name.h"
#include "common/settings.h"
#include "harness/reference_config.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Case names become folder names for failure artefacts.
bool is_safe_name(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.')
      return false;
  return true;
}

const std::vector<std::string> kErrorMetrics = {"rel_mse_trimmed", "rel_mse", "mse", "mape"};

bool is_power_of_two(uint64_t v) {
  return v > 0 && (v & (v - 1)) == 0;
}

ConsistencyGateSpec parse_consistency(JsonObject o) {
  ConsistencyGateSpec spec;
  spec.alpha = o.get_double_or("alpha", spec.alpha, Range::open(0.0, 1.0));
  spec.pass_fraction =
      o.get_double_or("pass_fraction", spec.pass_fraction, Range::left_open(0.0, 1.0));
  spec.variance_floor =
      o.get_double_or("variance_floor", spec.variance_floor, Range::greater_than(0.0));
  o.finish();
  return spec;
}

ConvergenceGateSpec parse_convergence(JsonObject o, const CheckCase& c) {
  ConvergenceGateSpec spec;
  const std::string kind = o.exactly_one_of({"slope", "falling_residual"});
  if (kind == "falling_residual") {
    const JsonValue v = o.required("falling_residual");
    if (!v.as_bool()) v.fail("must be true (leave the gate out to disable it)");
    spec.kind = ConvergenceGateSpec::Kind::FallingResidual;
  } else {
    const JsonValue slope = o.required("slope");
    const auto band = slope.as_array(2, 2);
    spec.slope_min = band[0].as_double(Range::less_than(0.0));
    spec.slope_max = band[1].as_double(Range::at_most(0.0));
    if (spec.slope_min >= spec.slope_max)
      slope.fail("expected [lowest, highest] with lowest < highest");
    spec.from_samples =
        static_cast<uint64_t>(o.get_int_or("from_samples", 4, Range::closed(1, 1 << 20)));
    if (!is_power_of_two(spec.from_samples))
      o.required("from_samples").fail("must be a power of two (a checkpoint)");
    // A slope over at least four doublings (docs/testing.md, "Convergence rates").
    if (c.samples < 16 * spec.from_samples)
      o.value().fail("a slope needs at least four doublings: the case's samples (" +
                     std::to_string(c.samples) + ") must be at least 16 × from_samples (" +
                     std::to_string(spec.from_samples) + ")");
  }
  o.finish();
  return spec;
}

// The significance level and tolerance shared by the two aggregate gates.
void parse_aggregate_level(JsonObject& o, double& alpha, double& relative_tolerance) {
  alpha = o.get_double_or("alpha", alpha, Range::open(0.0, 1.0));
  relative_tolerance =
      o.get_double_or("relative_tolerance", relative_tolerance, Range::closed(0.0, 1.0));
}

ImageMeanGateSpec parse_image_mean(JsonObject o) {
  ImageMeanGateSpec spec;
  parse_aggregate_level(o, spec.alpha, spec.relative_tolerance);
  o.finish();
  return spec;
}

BlockMeansGateSpec parse_block_means(JsonObject o) {
  BlockMeansGateSpec spec;
  if (auto blocks = o.optional("blocks")) {
    const auto sides = blocks->as_array(2, 2);
    spec.blocks_x = sides[0].as_int(Range::closed(1, 64));
    spec.blocks_y = sides[1].as_int(Range::closed(1, 64));
  }
  parse_aggregate_level(o, spec.alpha, spec.relative_tolerance);
  o.finish();
  return spec;
}

}  // namespace

CheckSuite parse_check_suite(const json& root, const std::string& file,
                             const fs::path& base_folder) {
  CheckSuite suite;
  suite.file = file;
  JsonObject top = JsonValue(root, file).as_object();
  top.get_int("format", Range::closed(1, 1));
  suite.name = top.get_string_or("name", "check");
  if (!is_safe_name(suite.name))
    top.required("name").fail("names may hold letters, digits, '-', '_' and '.' only");
  {
    fs::path baselines = top.required("baselines", "the baseline file").as_nonempty_string();
    suite.baselines =
        (baselines.is_relative() ? base_folder / baselines : baselines).lexically_normal();
  }
  if (auto reference = top.optional("reference")) {
    JsonObject r = reference->as_object();
    suite.reference_pinned_folder = read_pinned_reference_folder(r, base_folder);
    if (!suite.reference_pinned_folder) {
      suite.reference_samples =
          static_cast<uint64_t>(r.get_int_or("samples", 4096, Range::closed(1, 1 << 24)));
      suite.reference_seed = static_cast<uint64_t>(r.get_int_or("seed", 0, Range::at_least(0.0)));
    }
    r.finish();
  }

  std::set<std::string> names;
  for (const JsonValue& item : top.required("cases", "an array of cases").as_array(1)) {
    JsonObject o = item.as_object();
    CheckCase c;
    c.json_path = item.path();
    c.name = o.get_nonempty_string("name");
    if (!is_safe_name(c.name))
      o.required("name").fail("names may hold letters, digits, '-', '_' and '.' only");
    if (!names.insert(c.name).second)
      o.required("name").fail("case '" + c.name + "' is defined twice");
    c.scene = o.get_nonempty_string("scene");
    if (c.scene.is_relative()) c.scene = (base_folder / c.scene).lexically_normal();
    if (auto resolution = o.optional("resolution")) {
      const auto sides = resolution->as_array(2, 2);
      c.resolution = std::make_pair(sides[0].as_int(Range::closed(1, 4096)),
                                    sides[1].as_int(Range::closed(1, 4096)));
    }
    const JsonValue name = o.required("algorithm", "an algorithm name");
    c.algorithm = name.as_nonempty_string();
    const AlgorithmEntry* entry = nullptr;
    try {
      entry = &find_algorithm(c.algorithm);
    } catch (const InputError& e) {
      name.fail(e.detail());
    }
    if (auto settings = o.optional("settings")) {
      const AlgorithmInfo info = entry->info();
      Settings::resolve_json(info.settings, settings->json(), info.name, file, settings->path());
      c.settings = settings->json();
    }
    const JsonValue seeds = o.required("seeds", "an array of seeds");
    std::set<uint64_t> distinct;
    for (const JsonValue& seed : seeds.as_array(1)) {
      c.seeds.push_back(static_cast<uint64_t>(seed.as_int64(Range::closed(0.0, 1e15))));
      if (!distinct.insert(c.seeds.back()).second) seed.fail("seed used twice in this case");
    }
    c.samples = static_cast<uint64_t>(o.get_int("samples", Range::closed(1, 1 << 20)));

    JsonObject gates = o.required("gates", "an object of gates").as_object();
    if (auto g = gates.optional("consistency")) c.consistency = parse_consistency(g->as_object());
    if (auto g = gates.optional("convergence"))
      c.convergence = parse_convergence(g->as_object(), c);
    // A standard deviation over seeds needs a few of them.
    const bool needs_spread = gates.has("error_at_budget") || gates.has("bias") ||
                              gates.has("image_mean") || gates.has("block_means");
    if (auto g = gates.optional("error_at_budget")) {
      JsonObject e = g->as_object();
      ErrorAtBudgetGateSpec spec;
      spec.samples = static_cast<uint64_t>(e.get_int("samples", Range::closed(1, 1 << 20)));
      if (spec.samples > c.samples)
        e.required("samples").fail("must be at most the case's samples (" +
                                   std::to_string(c.samples) + ")");
      spec.sigmas = e.get_double_or("sigmas", spec.sigmas, Range::greater_than(0.0));
      if (auto metric = e.optional("metric"))
        spec.metric = kErrorMetrics[metric->as_choice(kErrorMetrics)];
      e.finish();
      c.error_at_budget = spec;
    }
    if (auto g = gates.optional("bias")) {
      JsonObject b = g->as_object();
      BiasGateSpec spec;
      spec.sigmas = b.get_double_or("sigmas", spec.sigmas, Range::greater_than(0.0));
      spec.min_half_width =
          b.get_double_or("min_half_width", spec.min_half_width, Range::at_least(0.0));
      b.finish();
      c.bias = spec;
    }
    if (auto g = gates.optional("image_mean")) c.image_mean = parse_image_mean(g->as_object());
    if (auto g = gates.optional("block_means")) c.block_means = parse_block_means(g->as_object());
    gates.finish();
    if (needs_spread && c.seeds.size() < 3)
      seeds.fail(
          "error_at_budget, bias, image_mean and block_means need at least 3 seeds (a spread "
          "over seeds)");
    o.finish();
    suite.cases.push_back(std::move(c));
  }
  top.finish();
  suite.source = root;
  return suite;
}

CheckSuite load_check_suite(const fs::path& file) {
  return parse_check_suite(load_json_file(file), file.string(), file.parent_path());
}

void select_check_cases(CheckSuite& suite, const std::vector<std::string>& names) {
  std::vector<std::string> known;
  for (const CheckCase& c : suite.cases) known.push_back(c.name);
  const std::set<std::string> wanted(names.begin(), names.end());
  for (const std::string& name : wanted)
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(
          suite.file.string(), "cases",
          "--case '" + name + "': the suite has no such case" + did_you_mean(name, known));
  std::erase_if(suite.cases, [&](const CheckCase& c) { return !wanted.contains(c.name); });
}

}  // namespace gibench
