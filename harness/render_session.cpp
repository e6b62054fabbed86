#include "harness/render_session.h"

#include <tbb/info.h>

#include <limits>
#include <stdexcept>

#include "common/stopwatch.h"
#include "harness/time_budget.h"

namespace gibench {

namespace {

constexpr uint64_t kNoCheckpoint = std::numeric_limits<uint64_t>::max();
// Algorithm::advance takes an int.
constexpr uint64_t kMaxPassesPerCall = uint64_t{1} << 30;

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
  const Stopwatch stopwatch;
  algorithm_->prepare(view_, settings, seed);
  progress_.prepare_seconds = stopwatch.seconds();
  prepared_ = true;
}

void RenderSession::advance(uint64_t passes) {
  const Stopwatch stopwatch;
  algorithm_->advance(film_, static_cast<int>(passes));
  progress_.render_seconds += stopwatch.seconds();
  progress_.passes += passes;
  ++progress_.advance_calls;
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
    const double before = progress_.render_seconds;
    advance(step);
    history.last_call_seconds = progress_.render_seconds - before;
    history.last_call_passes = step;
    const bool at_checkpoint = progress_.passes == checkpoint;
    if (!schedule.final_only_schedule() && (timed || at_checkpoint)) report();
  }
  if (!reported_any || reported_passes != progress_.passes) report();
}

}  // namespace gibench
