#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "algorithms/registry.h"
#include "common/input_error.h"
#include "common/scene_loader.h"
#include "harness/algorithm_docs.h"
#include "harness/commands.h"
#include "harness/peer_renderer.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

int algorithms_command(bool as_json, bool as_markdown) {
  if (as_markdown) {
    std::printf("%s", all_settings_tables_markdown().c_str());
    return 0;
  }
  auto settings_json = [](const std::vector<SettingSpec>& specs) {
    json settings = json::array();
    for (const SettingSpec& s : specs)
      settings.push_back({{"name", s.name},
                          {"default", s.default_value},
                          {"range", s.describe_range()},
                          {"description", s.description}});
    return settings;
  };
  json all = json::array();
  for (const AlgorithmEntry& entry : algorithm_table()) {
    const AlgorithmInfo info = entry.info();
    all.push_back({{"name", info.name},
                   {"description", info.description},
                   {"peer", false},
                   {"supported_features", info.supported.names()},
                   {"pass_unit", info.pass_unit},
                   {"pass_is_sample_per_pixel", info.pass_is_sample_per_pixel},
                   {"settings", settings_json(info.settings)}});
  }
  // Peer renderers (harness/peer_renderer.h) run in matrices only, beside the algorithms.
  for (const PeerRendererInfo& peer : peer_renderer_table())
    all.push_back({{"name", peer.name},
                   {"description", peer.description + "; matrix configurations only"},
                   {"peer", true},
                   {"supported_features", peer.supported.names()},
                   {"pass_unit", peer.pass_unit},
                   {"pass_is_sample_per_pixel", true},
                   {"settings", settings_json(peer.settings)}});
  if (as_json) {
    std::printf("%s\n", all.dump(2).c_str());
    return 0;
  }
  for (const json& a : all) {
    std::printf("%s — %s\n", a["name"].get<std::string>().c_str(),
                a["description"].get<std::string>().c_str());
    std::string features;
    for (const auto& f : a["supported_features"])
      features += (features.empty() ? "" : ", ") + f.get<std::string>();
    std::printf("  supports: %s\n  one pass: %s\n  settings:\n", features.c_str(),
                a["pass_unit"].get<std::string>().c_str());
    for (const json& s : a["settings"])
      std::printf("    %-18s default %-6s %s — %s\n", s["name"].get<std::string>().c_str(),
                  s["default"].dump().c_str(), s["range"].get<std::string>().c_str(),
                  s["description"].get<std::string>().c_str());
  }
  return 0;
}

int scenes_command(const fs::path& folder, bool as_json) {
  if (!fs::is_directory(folder))
    throw InputError(folder.string(), "", "not a folder of scene files");
  std::vector<fs::path> files;
  for (const auto& item : fs::directory_iterator(folder))
    if (item.is_regular_file() && item.path().extension() == ".json") files.push_back(item.path());
  std::sort(files.begin(), files.end());

  int status = 0;
  json all = json::array();
  for (const fs::path& file : files) {
    json row = {{"file", file.string()}};
    try {
      const Scene scene = load_scene(file);
      const FeatureSet required = required_features(scene);
      row["name"] = scene.metadata.name;
      row["description"] = scene.metadata.description;
      row["required_features"] = required.names();
      row["reference_algorithm"] = scene.metadata.reference_algorithm;
      json runs = json::array(), refuses = json::object();
      for (const AlgorithmEntry& entry : algorithm_table()) {
        const AlgorithmInfo info = entry.info();
        const FeatureSet missing = required.missing_from(info.supported);
        if (missing.empty()) {
          runs.push_back(info.name);
        } else {
          refuses[info.name] = missing.names();
        }
      }
      row["algorithms"] = runs;
      row["not_applicable"] = refuses;
    } catch (const InputError& error) {
      row["error"] = error.what();
      status = 2;
    }
    all.push_back(row);
  }
  if (as_json) {
    std::printf("%s\n", all.dump(2).c_str());
    return status;
  }
  for (const json& row : all) {
    if (row.contains("error")) {
      std::printf("%s\n  error: %s\n", row["file"].get<std::string>().c_str(),
                  row["error"].get<std::string>().c_str());
      continue;
    }
    auto join = [](const json& list) {
      std::string out;
      for (const auto& item : list) out += (out.empty() ? "" : ", ") + item.get<std::string>();
      return out.empty() ? std::string("(none)") : out;
    };
    std::printf("%s (%s)\n  %s\n  requires: %s\n  runs with: %s\n",
                row["name"].get<std::string>().c_str(), row["file"].get<std::string>().c_str(),
                row["description"].get<std::string>().c_str(),
                join(row["required_features"]).c_str(), join(row["algorithms"]).c_str());
    for (const auto& [name, missing] : row["not_applicable"].items())
      std::printf("  not %s: lacks %s\n", name.c_str(), join(missing).c_str());
  }
  return status;
}

}  // namespace gibench
