#include "harness/mitsuba_peer.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "common/image_io.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "harness/child_process.h"
#include "harness/interrupt.h"
#include "harness/shipped_data.h"

namespace gibench {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// Dr.Jit's LLVM back end finds libLLVM through DRJIT_LIBLLVM_PATH; Debian 12's libllvm19
// (installed by `scripts/setup.sh --mitsuba`) puts it here.
constexpr const char* kDebianLibLlvm = "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1";

constexpr uint64_t kMaxRenders = 16;

// Mitsuba takes 32-bit seeds; the script keeps 2^32 − 1 for its warm-up render.
uint32_t render_seed(uint64_t cell_seed, uint64_t render_index) {
  return static_cast<uint32_t>(mix64(mix64(cell_seed) ^ render_index) % 0xffffffffULL);
}

// The end of the script's output, for a message: its error is on the last lines.
std::string read_log_tail(const fs::path& log) {
  const std::optional<std::string> text = try_read_text_file(log);
  if (!text) return "(no output)";
  std::string tail = text->size() > 2000 ? text->substr(text->size() - 2000) : *text;
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r')) tail.pop_back();
  return tail;
}

RgbImage read_render(const fs::path& file, int width, int height, uint64_t& nonfinite) {
  const FloatImage image = read_image(file);
  if (image.width != width || image.height != height)
    throw std::runtime_error(fmt::format("Mitsuba's image {} is {}x{}, the scene's film {}x{}",
                                         file.string(), image.width, image.height, width, height));
  int channel[3] = {-1, -1, -1};
  for (size_t c = 0; c < image.channel_names.size(); ++c) {
    const std::string& name = image.channel_names[c];
    if (name == "R") channel[0] = static_cast<int>(c);
    if (name == "G") channel[1] = static_cast<int>(c);
    if (name == "B") channel[2] = static_cast<int>(c);
  }
  if (channel[0] < 0 || channel[1] < 0 || channel[2] < 0)
    throw std::runtime_error("Mitsuba's image " + file.string() + " has no R, G and B channels");
  const size_t stride = image.channel_names.size();
  RgbImage out(width, height);
  nonfinite = 0;
  for (size_t i = 0; i < out.pixels.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const float v = image.pixels[i * stride + static_cast<size_t>(channel[k])];
      if (!std::isfinite(v)) ++nonfinite;
      out.pixels[i][k] = std::isfinite(v) ? v : 0.0;
    }
  return out;
}

}  // namespace

fs::path mitsuba_python() {
  if (const char* python = std::getenv("GIBENCH_MITSUBA_PYTHON"); python && *python) return python;
  return shipped_data_root() / ".venv-mitsuba" / "bin" / "python";
}

MitsubaRun run_mitsuba(const MitsubaRunRequest& request, int width, int height) {
  if (request.samples_per_pixel.has_value() == request.seconds.has_value())
    throw std::logic_error("run_mitsuba needs exactly one of a sample and a time budget");
  const fs::path python = mitsuba_python();
  std::error_code error;
  if (!fs::exists(python, error))
    throw std::runtime_error("Mitsuba 3 is not installed: no Python at " + python.string() +
                             "; `scripts/setup.sh --mitsuba` makes that virtual environment, or "
                             "set GIBENCH_MITSUBA_PYTHON to a Python that can import mitsuba");
  const fs::path script = shipped_data_root() / "scripts" / "mitsuba_render.py";
  fs::create_directories(request.work_folder);
  const int64_t max_depth = request.max_bounces < 0 ? -1 : request.max_bounces + 1;
  // One seed per render the script may make: a time budget's renders stop well before.
  std::string seeds;
  for (uint64_t k = 0; k < kMaxRenders; ++k) {
    if (k > 0) seeds += ',';
    seeds += std::to_string(render_seed(request.seed, k));
  }

  std::vector<std::string> argv = {"/usr/bin/env"};
  const char* libllvm = std::getenv("DRJIT_LIBLLVM_PATH");
  if ((!libllvm || !*libllvm) && fs::exists(kDebianLibLlvm, error))
    argv.push_back(std::string("DRJIT_LIBLLVM_PATH=") + kDebianLibLlvm);
  for (const std::string& arg :
       {python.string(), script.string(), std::string("--scene"), request.scene_xml.string(),
        std::string("--variant"), request.variant, std::string("--max-depth"),
        std::to_string(max_depth), std::string("--rr-depth"), std::to_string(request.rr_depth),
        std::string("--threads"), std::to_string(request.threads), std::string("--seeds"), seeds,
        std::string("--calibration-spp"), std::to_string(request.calibration_spp),
        std::string("--out-dir"), request.work_folder.string()})
    argv.push_back(arg);
  if (request.samples_per_pixel) {
    argv.push_back("--spp");
    argv.push_back(std::to_string(*request.samples_per_pixel));
  } else {
    argv.push_back("--seconds");
    argv.push_back(fmt::format("{}", *request.seconds));
  }

  const fs::path log = request.work_folder / "mitsuba.log";
  {
    ChildProcess child(argv, log);
    for (;;) {
      const ChildProcess::Event event = child.next(0.1);
      if (event.kind == ChildProcess::Event::Kind::Ended) break;
      if (interrupt_requested()) {
        child.kill_group(1.0);
        throw Interrupted{};
      }
    }
    const ChildExit& exit = child.exit_status();
    if (exit.signaled || exit.exit_code != 0)
      throw std::runtime_error(
          fmt::format("Mitsuba 3 ({}) {}: {}", request.variant,
                      exit.signaled ? fmt::format("was killed by signal {}", exit.signal)
                                    : fmt::format("exited with status {}", exit.exit_code),
                      read_log_tail(log)));
  }

  MitsubaRun run;
  const fs::path result_file = request.work_folder / "result.json";
  const std::optional<std::string> result_text = try_read_text_file(result_file);
  if (!result_text) throw std::runtime_error("Mitsuba 3 wrote no " + result_file.string());
  try {
    run.record = json::parse(*result_text);
  } catch (const json::exception& e) {
    throw std::runtime_error("cannot read " + result_file.string() + ": " + e.what());
  }
  if (!run.record.is_object() || !run.record.contains("renders") ||
      !run.record["renders"].is_array() || run.record["renders"].empty())
    throw std::runtime_error(result_file.string() + " lists no renders");
  for (const json& r : run.record["renders"]) {
    MitsubaRender render;
    render.samples_per_pixel = r.at("spp").get<uint64_t>();
    render.seed = r.at("seed").get<uint32_t>();
    render.seconds = r.at("seconds").get<double>();
    render.image = read_render(request.work_folder / r.at("image").get<std::string>(), width,
                               height, render.nonfinite_values);
    run.renders.push_back(std::move(render));
  }
  return run;
}

}  // namespace gibench
