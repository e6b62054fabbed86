#include "harness/render_session.h"

#include <tbb/info.h>

#include <limits>
#include <stdexcept>

#include "common/stopwatch.h"
#include "harness/interrupt.h"
#include "harness/progress_meter.h"
#include "harness/time_budget.h"

namespace gibench {

namespace {

constexpr uint64_t kNoCheckpoint = std::numeric_limits<uint64_t>::max();
// Algorithm::advance takes an int.
constexpr uint64_t kMaxPassesPerCall = uint64_t{1} << 30;
// A session shown on a meter keeps its calls about this short.
constexpr double kShownCallSeconds = 0.25;

}  // namespace

CheckpointSchedule CheckpointSchedule::doubling() {
  CheckpointSchedule s;
  s.kind_ = Kind::Doubling;
  return s;
}

CheckpointSchedule CheckpointSchedule::at(std::set<uint64_t> passes) {
  CheckpointSchedule s;
  s.kind_ = Kind::Explicit;
  s.passes_ = std::move(passes);
  return s;
}

CheckpointSchedule CheckpointSchedule::final_only() {
  return CheckpointSchedule{};
}

uint64_t CheckpointSchedule::next_after(uint64_t passes) const {
  switch (kind_) {
    case Kind::Doubling:
      return passes == 0 ? 1 : 2 * passes;
    case Kind::Explicit: {
      const auto it = passes_.upper_bound(passes);
      return it == passes_.end() ? kNoCheckpoint : *it;
    }
    case Kind::FinalOnly:
      break;
  }
  return kNoCheckpoint;
}

RenderSession::RenderSession(const SceneView& view, std::unique_ptr<Algorithm> algorithm,
                             int threads)
    : threads_(threads > 0 ? threads : tbb::info::default_concurrency()),
      algorithm_(std::move(algorithm)),
      view_(view),
      film_(view.scene().camera.width, view.scene().camera.height) {
  parallelism_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                       static_cast<size_t>(threads_));
}

RenderSession::~RenderSession() {
  // The algorithm's threads and data go before the thread limit is lifted.
  algorithm_.reset();
}

void RenderSession::prepare(const Settings& settings, uint64_t seed) {
  throw_if_interrupted();
  if (meter_) meter_->begin_phase("prepare");
  const Stopwatch stopwatch;
  algorithm_->prepare(view_, settings, seed);
  progress_.prepare_seconds = stopwatch.seconds();
  prepared_ = true;
  if (meter_) meter_->end_phase(progress_.prepare_seconds);
}

void RenderSession::advance(uint64_t passes) {
  const Stopwatch stopwatch;
  algorithm_->advance(film_, static_cast<int>(passes));
  progress_.render_seconds += stopwatch.seconds();
  progress_.passes += passes;
  ++progress_.advance_calls;
}

uint64_t RenderSession::shown_call_passes(const Budget& budget) const {
  // The first call is one pass; then the rate says how many fit in a short call.
  if (progress_.passes == 0 || !(progress_.render_seconds > 0.0)) return 1;
  const double rate = static_cast<double>(progress_.passes) / progress_.render_seconds;
  uint64_t passes = std::max<uint64_t>(1, static_cast<uint64_t>(rate * kShownCallSeconds));
  // A sample budget is shown in steps of at most 1%.
  if (budget.kind == Budget::Kind::Samples)
    passes = std::min(passes, std::max<uint64_t>(1, (budget.samples + 99) / 100));
  return passes;
}

void RenderSession::run(const Budget& budget, const CheckpointSchedule& schedule,
                        const CheckpointCallback& on_checkpoint) {
  if (!prepared_) throw std::logic_error("RenderSession::run before prepare");
  const bool timed = budget.kind == Budget::Kind::Seconds;
  const std::optional<TimeBudgetRule> rule =
      timed ? std::optional<TimeBudgetRule>(TimeBudgetRule(budget.seconds)) : std::nullopt;
  TimeBudgetRule::History history;
  uint64_t reported_passes = 0;
  bool reported_any = false;
  auto report = [&] {
    if (on_checkpoint) on_checkpoint(progress_, film_);
    reported_passes = progress_.passes;
    reported_any = true;
  };
  while (true) {
    history.cost_seconds = progress_.total_seconds();
    history.render_seconds = progress_.render_seconds;
    history.passes = progress_.passes;
    uint64_t step = timed ? rule->next_passes(history) : budget.samples - progress_.passes;
    if (step == 0) break;
    const uint64_t checkpoint = schedule.next_after(progress_.passes);
    if (checkpoint != kNoCheckpoint) step = std::min(step, checkpoint - progress_.passes);
    step = std::min(step, kMaxPassesPerCall);
    // Each call costs what an algorithm does once per call (MLT writes its chains' histograms
    // to the film), so calls are split only for a meter that is shown.
    if (meter_ && meter_->enabled()) step = std::min(step, shown_call_passes(budget));
    throw_if_interrupted();
    const double before = progress_.render_seconds;
    advance(step);
    history.last_call_seconds = progress_.render_seconds - before;
    history.last_call_passes = step;
    const bool at_checkpoint = progress_.passes == checkpoint;
    if (meter_) {
      const double fraction =
          timed ? progress_.total_seconds() / budget.seconds
                : static_cast<double>(progress_.passes) / static_cast<double>(budget.samples);
      meter_->update(fraction, progress_.passes, progress_.render_seconds,
                     progress_.total_seconds());
    }
    if (!schedule.final_only_schedule() && (timed || at_checkpoint)) report();
  }
  if (!reported_any || reported_passes != progress_.passes) report();
  if (meter_) meter_->finish(progress_.passes, progress_.render_seconds, progress_.total_seconds());
}

}  // namespace gibench
