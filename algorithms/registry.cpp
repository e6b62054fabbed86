#include "algorithms/registry.h"

#include "algorithms/bdpt/bidirectional_path_tracer.h"
#include "algorithms/mlt/metropolis_light_transport.h"
#include "algorithms/path/path_tracer.h"
#include "algorithms/photon/photon_mapper.h"
#include "algorithms/photon/sppm.h"
#include "algorithms/radiosity/radiosity.h"
#include "algorithms/whitted/whitted_ray_tracer.h"
#include "common/input_error.h"
#include "common/nearest_name.h"

namespace gibench {

namespace {
template <class T>
std::unique_ptr<Algorithm> make() {
  return std::make_unique<T>();
}
}  // namespace

const std::vector<AlgorithmEntry>& algorithm_table() {
  static const std::vector<AlgorithmEntry> table = {
      {&PathTracer::info, &make<PathTracer>},
      {&WhittedRayTracer::info, &make<WhittedRayTracer>},
      {&Radiosity::info, &make<Radiosity>},
      {&PhotonMapper::info, &make<PhotonMapper>},
      {&StochasticProgressivePhotonMapper::info, &make<StochasticProgressivePhotonMapper>},
      {&BidirectionalPathTracer::info, &make<BidirectionalPathTracer>},
      {&MetropolisLightTransport::info, &make<MetropolisLightTransport>},
  };
  return table;
}

const AlgorithmEntry& find_algorithm(std::string_view name) {
  std::vector<std::string> names;
  for (const AlgorithmEntry& entry : algorithm_table()) {
    const AlgorithmInfo info = entry.info();
    if (info.name == name) return entry;
    names.push_back(info.name);
  }
  std::string listed;
  for (const auto& n : names) listed += (listed.empty() ? "" : ", ") + n;
  throw InputError("--algorithm", std::string(name),
                   "unknown algorithm" + did_you_mean(name, names) + "; available: " + listed);
}

}  // namespace gibench
