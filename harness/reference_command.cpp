#include <cstdio>

#include "harness/commands.h"
#include "harness/reference_store.h"

namespace gibench {

int reference_command(const ReferenceRequest& request,
                      const std::optional<std::filesystem::path>& store_option,
                      const std::optional<std::filesystem::path>& external) {
  const std::filesystem::path store = reference_store_folder(store_option);
  const Reference ref =
      external ? import_external_reference(request.scene_file, request.resolution, *external, store)
               : obtain_reference(request, store);
  std::printf("reference %s: %s\n", reference_origin_name(ref.origin), ref.exr.string().c_str());
  if (!ref.rebuild_reason.empty())
    std::printf("  rebuilt because: %s\n", ref.rebuild_reason.c_str());
  const auto& noise = ref.provenance["noise_mean_relative_standard_error"];
  if (noise.is_number())
    std::printf("  noise (mean relative standard error): %.4g\n", noise.get<double>());
  std::printf("  provenance: %s\n", ref.provenance_file.string().c_str());
  return 0;
}

}  // namespace gibench
