// gibench: a benchmark suite for global-illumination algorithms. See README.md.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <system_error>

#include "common/input_error.h"
#include "common/settings.h"
#include "harness/cli_spelling.h"
#include "harness/commands.h"
#include "harness/interrupt.h"
#include "harness/progress_meter.h"
#include "harness/shipped_data.h"
#include "harness/version_info.h"

int main(int argc, char** argv) {
  using namespace gibench;
  CLI::App app{
      "gibench — measures what global-illumination algorithms cost and how wrong "
      "they are.\nExit codes: 0 ok, 1 failed run, 2 bad usage or input."};
  app.require_subcommand(1);
  // Every option shows its default in --help ("[1024]"); subcommands inherit this. Options
  // whose default means "not given" clear it again below (default_str("")).
  app.option_defaults()->always_capture_default();
  app.set_version_flag(
      "--version", [] { return version_text(); },
      "Print the code version, the libraries, the CPU and Embree's ISA on it");

  // --no-progress, on every command that shows progress (harness/progress_meter.h).
  bool no_progress = false;
  const auto add_no_progress = [&no_progress](CLI::App* command) {
    command->add_flag("--no-progress", no_progress, "No progress lines on stderr");
  };

  // render
  RenderRequest request;
  RenderOutputOptions output;
  std::string resolution;
  std::vector<std::string> set_values;
  uint64_t spp = 0;
  double seconds = 0.0;
  CLI::App* render = app.add_subcommand("render", "Render one scene with one algorithm (or all)");
  render->add_option("--scene", request.scene_file, "Scene file (JSON)")->required();
  render
      ->add_option("--algorithm", request.algorithm,
                   "Algorithm name (see `gibench algorithms`), or 'all'")
      ->required();
  auto* spp_option = render->add_option("--spp", spp, "Samples (passes) per pixel")
                         ->default_str("")
                         ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 30));
  auto* time_option = render->add_option("--time", seconds, "Render-time budget in seconds")
                          ->default_str("")
                          ->check(CLI::Range(1e-6, 1e7));
  spp_option->excludes(time_option);
  // Every command names its output with --out (README, "Using gibench"); --output stays
  // an alias.
  render->add_option("-o,--out,--output", output.output, "Output EXR; PNG and JSON go beside it")
      ->required();
  render->add_option("--resolution", resolution, "WIDTHxHEIGHT, overrides the scene's");
  render->add_option("--seed", request.seed, "Random seed")->check(CLI::NonNegativeNumber);
  render->add_option("--threads", request.threads, "Worker threads (0: all)")
      ->check(CLI::Range(0, 4096));
  render->add_option("--set", set_values, "Algorithm setting key=value (repeatable)")
      ->default_str("");
  render->add_flag("--variance", output.variance_channels,
                   "Add per-pixel variance-of-the-mean channels to the EXR");
  render->add_option("--exposure", output.exposure, "PNG preview exposure in stops")
      ->check(CLI::Range(-64.0, 64.0));
  add_no_progress(render);

  // reference
  ReferenceRequest reference_request;
  std::vector<std::string> reference_scenes;
  std::string reference_resolution;
  std::vector<std::string> reference_set_values;
  std::string store_text, external_text;
  std::string pinned_dir_text = (shipped_scenes_folder() / "references").string();
  bool make_pin = false, verify_pins = false;
  PinRequest pin_request;
  VerifyOptions verify_options;
  double verify_seconds = 0.0;
  CLI::App* reference = app.add_subcommand(
      "reference",
      "Build (or reuse) a scene's high-sample reference in the reference store; with --pin, "
      "make a pinned reference; with --verify, re-verify the pinned references");
  reference
      ->add_option("--scene", reference_scenes,
                   "Scene file (JSON); with --verify, repeatable: only these scenes' pins")
      ->default_str("");
  auto* reference_spp_option =
      reference->add_option("--spp", reference_request.samples_per_pixel, "Samples per pixel")
          ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 30));
  reference->add_option("--resolution", reference_resolution,
                        "WIDTHxHEIGHT; with --verify, only the pins at this resolution");
  auto* reference_seed_option =
      reference->add_option("--seed", reference_request.seed, "Random seed")
          ->check(CLI::NonNegativeNumber);
  reference->add_option("--threads", reference_request.threads, "Worker threads (0: all)")
      ->check(CLI::Range(0, 4096));
  auto* reference_set_option =
      reference->add_option("--set", reference_set_values, "Reference-algorithm setting key=value")
          ->default_str("");
  auto* store_option =
      reference->add_option("--store", store_text,
                            "Store folder (default $GIBENCH_STORE, else $XDG_CACHE_HOME/gibench, "
                            "else ~/.cache/gibench)");
  auto* force_option =
      reference->add_flag("--force", reference_request.force_rebuild, "Rebuild even if stored");
  auto* external_option = reference->add_option(
      "--external", external_text, "Import this EXR (from another renderer) as the reference");
  auto* pin_option = reference->add_flag(
      "--pin", make_pin, "Make a pinned reference in --pinned-dir (docs/references.md)");
  auto* verify_option = reference->add_flag(
      "--verify", verify_pins,
      "Render the pinned references afresh and test them; exit 1 when one disagrees");
  auto* pinned_dir_option = reference->add_option(
      "--pinned-dir", pinned_dir_text, "Folder of pinned references (default scenes/references)");
  auto* closed_form_option = reference->add_flag(
      "--closed-form", pin_request.closed_form,
      "With --pin: write the scene's exact closed-form image (the white furnace)");
  auto* replace_option =
      reference->add_flag("--replace", pin_request.replace, "With --pin: replace an existing pin");
  auto* verify_time_option =
      reference
          ->add_option("--time", verify_seconds,
                       "With --verify: render seconds per pin (default 10), shared by "
                       "the seeds")
          ->default_str("")
          ->check(CLI::Range(1e-3, 1e7));
  size_t verify_seeds = 0;
  auto* verify_seeds_option =
      reference
          ->add_option("--seeds", verify_seeds,
                       "With --verify: independent renders per pin (default 4; 16 for sppm pins)")
          ->default_str("")
          ->check(CLI::Range(size_t{1}, size_t{1024}));
  pin_option->excludes(verify_option)->excludes(external_option)->excludes(force_option);
  pin_option->excludes(store_option);
  verify_option->excludes(external_option)->excludes(force_option)->excludes(store_option);
  verify_option->excludes(reference_seed_option)->excludes(reference_set_option);
  closed_form_option->needs(pin_option)->excludes(reference_spp_option);
  closed_form_option->excludes(reference_set_option);
  replace_option->needs(pin_option);
  verify_time_option->needs(verify_option)->excludes(reference_spp_option);
  verify_seeds_option->needs(verify_option);
  add_no_progress(reference);

  // matrix and merge
  std::string matrix_config_text, matrix_out = "out/matrix", shard_text, matrix_store_text;
  MatrixOptions matrix_options;
  CLI::App* matrix = app.add_subcommand(
      "matrix", "Run the benchmark matrix (scenes x algorithms x budgets x seeds)");
  matrix->add_option("--config", matrix_config_text,
                     "Matrix configuration (JSON); default: the embedded default matrix");
  matrix->add_option("--out", matrix_out, "Output folder (default out/matrix)");
  matrix->add_flag("--resume", matrix_options.resume, "Finish an interrupted run in --out");
  matrix->add_option("--shard", shard_text, "Run only slice I of N (I/N)");
  matrix->add_option("--threads", matrix_options.threads, "Worker threads (0: all)")
      ->check(CLI::Range(0, 4096));
  matrix->add_option("--store", matrix_store_text, "Reference store folder");
  size_t cell_index = 0;
  auto* cell_option =
      matrix
          ->add_option("--cell", cell_index,
                       "Run only cell INDEX into a prepared --out (one task of gibench slurm)")
          ->default_str("");
  cell_option->excludes(matrix->get_option("--shard"));
  // Not for people: the watchdog's cell process (docs/results-schema.md, "The watchdog").
  matrix
      ->add_flag("--worker", matrix_options.worker,
                 "Run the cells whose indices arrive on file descriptor 3 (the watchdog's child)")
      ->group("")
      ->excludes(cell_option)
      ->excludes(matrix->get_option("--shard"))
      ->excludes(matrix->get_option("--resume"));
  std::string watchdog_text, watchdog_seconds_text;
  matrix
      ->add_option("--watchdog", watchdog_text,
                   "Run the cells in a child process and kill a cell, recorded as failed, "
                   "after FACTOR x its budget (default 10; 0 or off: no deadline from the "
                   "budget; docs/results-schema.md)")
      ->type_name("FACTOR");
  matrix
      ->add_option("--watchdog-seconds", watchdog_seconds_text,
                   "Kill any cell, whatever its budget, after S seconds (runs it in a child "
                   "process even with --watchdog 0)")
      ->type_name("S");
  add_no_progress(matrix);
  std::vector<std::string> merge_inputs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "Join matrix shard outputs into one");
  merge->add_option("shards", merge_inputs, "Shard output folders")->required()->default_str("");
  merge->add_option("--out", merge_out, "Merged output folder")->required();
  bool merge_allow_incomplete = false;
  merge->add_flag("--allow-incomplete", merge_allow_incomplete,
                  "Exit 0 even when cells are missing from every shard");

  // slurm
  SlurmCommandOptions slurm_options;
  std::string slurm_store_text;
  size_t max_parallel = 0;
  CLI::App* slurm = app.add_subcommand(
      "slurm", "Write Slurm job arrays that run a matrix on a cluster; --submit submits them");
  slurm->add_option("--config", slurm_options.config, "Matrix configuration (JSON)")->required();
  slurm->add_option("--out", slurm_options.out, "Output folder on a shared file system")
      ->required();
  auto* max_parallel_option =
      slurm->add_option("--max-parallel", max_parallel, "Tasks of an array running at once")
          ->default_str("no limit");
  slurm->add_option("--partition", slurm_options.partition, "Slurm partition");
  slurm->add_option("--constraint", slurm_options.constraint,
                    "Node features the tasks need (pins cells to one node type)");
  slurm->add_option("--cpus-per-task", slurm_options.cpus_per_task, "CPUs (threads) per task")
      ->check(CLI::Range(1, 4096));
  slurm->add_option("--time-limit", slurm_options.time_limit, "sbatch --time for every job");
  slurm->add_option("--store", slurm_store_text, "Reference store folder on a shared file system");
  std::string slurm_watchdog_text, slurm_watchdog_seconds_text;
  slurm
      ->add_option("--watchdog", slurm_watchdog_text,
                   "Every task's gibench matrix --watchdog FACTOR (default 10)")
      ->type_name("FACTOR");
  slurm
      ->add_option("--watchdog-seconds", slurm_watchdog_seconds_text,
                   "Every task's gibench matrix --watchdog-seconds S")
      ->type_name("S");
  slurm->add_flag("--submit", slurm_options.submit, "Submit the jobs (default: write them only)");
  std::string report_folder, report_output;
  CLI::App* report = app.add_subcommand(
      "report", "Write the HTML report of a matrix output folder (default DIR/report.html)");
  report->add_option("dir", report_folder, "Matrix output folder (holds results.json)")->required();
  report->add_option("-o,--out,--output", report_output, "Report file (default DIR/report.html)");

  bool as_json = false;
  CLI::App* algorithms = app.add_subcommand("algorithms", "List algorithms, features, settings");
  bool as_markdown = false;
  auto* algorithms_json = algorithms->add_flag("--json", as_json, "Print JSON");
  algorithms->add_flag("--markdown", as_markdown, "Print the settings tables of docs/algorithms.md")
      ->excludes(algorithms_json);

  std::string scenes_dir = shipped_scenes_folder().string();
  CLI::App* scenes = app.add_subcommand("scenes", "List scenes, their features, who runs them");
  scenes->add_option("dir", scenes_dir, "Folder of scene files");
  scenes->add_flag("--json", as_json, "Print JSON");

  // export
  std::string export_scene, export_format, export_out;
  CLI::App* export_app =
      app.add_subcommand("export", "Write a scene in another renderer's format (Mitsuba 3 XML)");
  export_app->add_option("scene", export_scene, "Scene file (JSON or Mitsuba XML)")->required();
  export_app->add_option("--format", export_format, "Output format: mitsuba")->required();
  // Overwrites an existing file, as `gibench render` does, and says so.
  export_app->add_option("-o,--out,--output", export_out, "Output file (FILE.xml)")->required();

  // check
  std::string check_suite_text = (shipped_scenes_folder() / "check" / "default.json").string();
  std::string check_out = "out/check", check_store_text;
  CheckOptions check_options;
  CLI::App* check = app.add_subcommand(
      "check", "Run the statistical gates of a check suite; exit 1 when a gate fails");
  check->add_option("--suite", check_suite_text,
                    "Check suite (JSON); default: scenes/check/default.json");
  check->add_option("--out", check_out,
                    "Folder for check.json and failure maps (default out/check)");
  check->add_flag("--update-baselines", check_options.update_baselines,
                  "Rewrite the suite's baselines and say what moved");
  check->add_option("--store", check_store_text, "Reference store folder");
  check->add_option("--threads", check_options.threads, "Worker threads (0: all)")
      ->check(CLI::Range(0, 4096));
  check->add_option("--seed-offset", check_options.seed_offset,
                    "Add this to every case seed (false-alarm measurements)");
  check->add_option("--case", check_options.cases, "Run only this case of the suite (repeatable)")
      ->default_str("");
  add_no_progress(check);
  StressOptions stress_options;
  std::string stress_algorithm;
  std::string stress_out = "out/stress";
  CLI::App* stress = app.add_subcommand(
      "stress", "Run the numerical stress cases against every algorithm (docs/stress.md)");
  stress->add_option("--algorithm", stress_algorithm, "Only this algorithm");
  stress->add_option("--case", stress_options.cases, "Only this case (repeatable)")
      ->default_str("");
  stress->add_option("--out", stress_out, "Output folder for stress.json (default out/stress)");
  stress->add_option("--seed", stress_options.seed, "Random seed")->check(CLI::NonNegativeNumber);
  stress->add_flag("--mutate", stress_options.mutate,
                   "Run each case's deliberately broken input; exit 0 when every one fails");
  add_no_progress(stress);

  if (const auto error = misspelling_error(app, argc, argv)) {
    std::fprintf(stderr, "%s\n", error->c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  if (*render || *reference || *matrix || *check || *stress) {
    set_progress_enabled(!no_progress);
    install_interrupt_handler();
  }
  check_options.progress = !no_progress;
  try {
    if (*render) {
      if (!spp_option->empty()) request.budget.samples_per_pixel = spp;
      if (!time_option->empty()) request.budget.seconds = seconds;
      if (!resolution.empty()) request.resolution = parse_resolution(resolution);
      for (const std::string& kv : set_values) add_key_value(request.settings, kv);
      return render_command(request, output);
    }
    if (*reference) {
      if (verify_pins) {
        PinSelection selection;
        selection.scenes.assign(reference_scenes.begin(), reference_scenes.end());
        if (!reference_resolution.empty())
          selection.resolution = parse_resolution(reference_resolution);
        if (!verify_seeds_option->empty()) verify_options.seeds = verify_seeds;
        if (!reference_spp_option->empty())
          verify_options.samples_per_pixel = reference_request.samples_per_pixel;
        else
          verify_options.seconds = verify_time_option->empty() ? 10.0 : verify_seconds;
        verify_options.threads = reference_request.threads;
        verify_options.source_dir = shipped_data_root();
        return verify_pins_command(pinned_dir_text, selection, verify_options);
      }
      if (reference_scenes.size() != 1)
        throw InputError("--scene", "", "give exactly one scene file (several only with --verify)");
      reference_request.scene_file = reference_scenes[0];
      if (!reference_resolution.empty())
        reference_request.resolution = parse_resolution(reference_resolution);
      for (const std::string& kv : reference_set_values)
        add_key_value(reference_request.settings, kv);
      if (!pinned_dir_option->empty() && !make_pin)
        throw InputError("--pinned-dir", pinned_dir_text, "applies only with --pin or --verify");
      if (make_pin) {
        if (reference_spp_option->empty() && !pin_request.closed_form)
          throw InputError("--pin", "",
                           "give --spp N (samples per pixel of the reference algorithm) or "
                           "--closed-form");
        pin_request.scene_file = reference_request.scene_file;
        pin_request.resolution = reference_request.resolution;
        pin_request.pinned_folder = pinned_dir_text;
        pin_request.source_dir = shipped_data_root();
        if (!pin_request.closed_form)
          pin_request.samples_per_pixel = reference_request.samples_per_pixel;
        pin_request.seed = reference_request.seed;
        pin_request.threads = reference_request.threads;
        pin_request.settings = reference_request.settings;
        pin_request.progress = true;
        return pin_command(pin_request);
      }
      std::optional<std::filesystem::path> store, external;
      if (!store_text.empty()) store = store_text;
      if (!external_text.empty()) external = external_text;
      return reference_command(reference_request, store, external);
    }
    if (*matrix) {
      // Checked first: a bad value stops the run before any cell (exit 2).
      matrix_options.watchdog.factor =
          watchdog_text.empty() ? kDefaultWatchdogFactor : parse_watchdog_factor(watchdog_text);
      if (!watchdog_seconds_text.empty())
        matrix_options.watchdog.cap_seconds = parse_watchdog_seconds(watchdog_seconds_text);
      matrix_options.out = matrix_out;
      std::optional<std::filesystem::path> store, config;
      if (!matrix_store_text.empty()) store = matrix_store_text;
      if (!matrix_config_text.empty()) config = matrix_config_text;
      matrix_options.store = reference_store_folder(store);
      if (!shard_text.empty()) {
        const auto [index, count] = parse_shard(shard_text);
        matrix_options.shard_index = index;
        matrix_options.shard_count = count;
      }
      if (!cell_option->empty()) matrix_options.cell_index = cell_index;
      return matrix_command(config, shipped_scenes_folder(), matrix_options);
    }
    if (*merge) {
      std::vector<std::filesystem::path> shards(merge_inputs.begin(), merge_inputs.end());
      return merge_command(shards, merge_out, merge_allow_incomplete);
    }
    if (*slurm) {
      // Checked here as `gibench matrix` checks them, so that no task fails on them.
      if (!slurm_watchdog_text.empty()) {
        parse_watchdog_factor(slurm_watchdog_text);
        slurm_options.watchdog_options.emplace_back("--watchdog", slurm_watchdog_text);
      }
      if (!slurm_watchdog_seconds_text.empty()) {
        parse_watchdog_seconds(slurm_watchdog_seconds_text);
        slurm_options.watchdog_options.emplace_back("--watchdog-seconds",
                                                    slurm_watchdog_seconds_text);
      }
      if (!max_parallel_option->empty()) slurm_options.max_parallel = max_parallel;
      if (!slurm_store_text.empty()) slurm_options.store = slurm_store_text;
      return slurm_command(slurm_options);
    }
    if (*report) {
      std::optional<std::filesystem::path> report_file;
      if (!report_output.empty()) report_file = report_output;
      return report_command(report_folder, report_file);
    }
    if (*check) {
      check_options.out = check_out;
      std::optional<std::filesystem::path> store;
      if (!check_store_text.empty()) store = check_store_text;
      check_options.store = reference_store_folder(store);
      return check_command(check_suite_text, check_options);
    }
    if (*stress) {
      if (!stress_algorithm.empty()) stress_options.algorithm = stress_algorithm;
      stress_options.out = stress_out;
      stress_options.scenes_folder = shipped_scenes_folder();
      return stress_command(stress_options);
    }
    if (*export_app) return export_command(export_scene, export_format, export_out);
    if (*algorithms) return algorithms_command(as_json, as_markdown);
    if (*scenes) return scenes_command(scenes_dir, as_json);
  } catch (const Interrupted&) {
    // Commands with outputs to account for catch it themselves; here, nothing was kept.
    std::fprintf(stderr, "gibench: interrupted: nothing was written\n");
    return kInterruptedExitCode;
  } catch (const InputError& e) {
    std::fprintf(stderr, "gibench: error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder named on the command line that cannot be created (a file in its place, a
    // read-only parent) is bad input, reported with the path.
    if (e.code() == std::errc::not_a_directory || e.code() == std::errc::file_exists ||
        e.code() == std::errc::permission_denied || e.code() == std::errc::read_only_file_system) {
      std::fprintf(stderr, "gibench: error: %s\n", e.what());
      return 2;
    }
    std::fprintf(stderr, "gibench: run failed: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gibench: run failed: %s\n", e.what());
    return 1;
  }
  return 2;
}
