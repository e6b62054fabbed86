// Renderers outside gibench that a matrix runs beside its own algorithms, so that a result
// can be read against a renderer its reader already trusts (docs/peers.md). A peer is named
// "<renderer>:<integrator>" ("mitsuba:path") wherever an algorithm is named in a matrix
// configuration; it declares settings and the features it models as an algorithm does, and
// the matrix runs it under the same budgets, against the same references, into the same
// cell records.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/features.h"
#include "common/settings.h"

namespace gibench {

struct PeerRendererInfo {
  std::string name;  // "mitsuba:path"
  std::string description;
  std::vector<SettingSpec> settings;
  FeatureSet supported;
  std::string pass_unit = "sample per pixel";
};

// Whether `name` has the peer form "<renderer>:<integrator>" (no algorithm has a colon).
bool names_peer_renderer(std::string_view name);

const std::vector<PeerRendererInfo>& peer_renderer_table();

// The peer named `name`; an InputError listing the peers (and the nearest) otherwise.
const PeerRendererInfo& find_peer_renderer(std::string_view name);

}  // namespace gibench
