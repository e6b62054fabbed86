#include "harness/peer_renderer.h"

#include "common/input_error.h"
#include "common/nearest_name.h"

namespace gibench {

bool names_peer_renderer(std::string_view name) {
  return name.find(':') != std::string_view::npos;
}

const std::vector<PeerRendererInfo>& peer_renderer_table() {
  static const std::vector<PeerRendererInfo> table = [] {
    PeerRendererInfo mitsuba_path;
    mitsuba_path.name = "mitsuba:path";
    mitsuba_path.description =
        "Mitsuba 3's unidirectional path tracer (next-event estimation, MIS), run on the "
        "scene exported by `gibench export --format mitsuba` (docs/peers.md)";
    mitsuba_path.settings = {
        SettingSpec::choice("variant", "llvm_ad_rgb", {"llvm_ad_rgb", "scalar_rgb"},
                            "Mitsuba variant: vectorised over all cores by Dr.Jit's LLVM back "
                            "end, or one path at a time"),
        max_bounces_setting("path", "Mitsuba's max_depth is this + 1"),
        SettingSpec::integer("rr_depth", 5, 1, 1000000,
                             "Mitsuba's rr_depth: the path depth at which its Russian "
                             "roulette starts"),
        SettingSpec::integer("calibration_spp", 4, 1, 65536,
                             "time budgets: samples per pixel of the first render, whose "
                             "rate sizes the second (docs/peers.md)"),
    };
    // What `gibench export --format mitsuba` writes exactly (common/mitsuba_xml_export.h);
    // scene-specific limits (a two-sided emitter, Schlick's F0 < 1) are obstacles found per
    // scene. Caustics from delta lights stay out, as for gibench's own path tracer: Mitsuba's
    // path tracer samples them no better.
    mitsuba_path.supported = {
        Feature::DiffuseMaterial,  Feature::MirrorMaterial,  Feature::DielectricMaterial,
        Feature::GlossyMaterial,   Feature::AreaLight,       Feature::PointLight,
        Feature::DirectionalLight, Feature::BackgroundLight, Feature::TriangleMesh,
        Feature::AnalyticSphere,   Feature::Instancing,      Feature::ShadingNormals};
    return std::vector<PeerRendererInfo>{mitsuba_path};
  }();
  return table;
}

const PeerRendererInfo& find_peer_renderer(std::string_view name) {
  std::vector<std::string> names;
  for (const PeerRendererInfo& info : peer_renderer_table()) {
    if (info.name == name) return info;
    names.push_back(info.name);
  }
  std::string listed;
  for (const auto& n : names) listed += (listed.empty() ? "" : ", ") + n;
  throw InputError("--algorithm", std::string(name),
                   "unknown peer renderer '" + std::string(name) + "'" + did_you_mean(name, names) +
                       "; available: " + listed);
}

}  // namespace gibench
