// One render of one algorithm on a built scene view, run the same way by every harness
// command (render, reference, matrix, check, stress): the worker threads limited for its
// lifetime, `prepare` timed, then progressive `advance` calls timed one by one until the
// budget is spent, and the film inspected at checkpoints outside the timed region.
//
// What is timed (docs/design.md, "Measuring honestly"): steady-clock wall time around
// `prepare` and around each `advance` call, nothing else. The scene view (the BVH) is built
// before and shared by every render of a scene, so it is not part of a render's cost. A time
// budget covers prepare + render and is kept by TimeBudgetRule (harness/time_budget.h): the
// passes of each call are sized from the measured rate, so the cost ends within 5% of the
// budget, or past it by one pass when a pass is coarser than that.
//
// Between `advance` calls the loop looks for Ctrl-C (harness/interrupt.h) and throws
// Interrupted; a call in progress, and `prepare`, run to their end first. A session shown on a
// ProgressMeter (show_progress) reports to it after every call and keeps each call short:
// at most about a quarter of a second at the measured rate and, for a sample budget, 1% of
// the passes, so that the meter moves and Ctrl-C is noticed within a fraction of a second.
// The image does not depend on how the passes are split into calls.
#pragma once

#include <tbb/global_control.h>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "common/algorithm.h"
#include "common/film.h"
#include "harness/budget.h"

namespace gibench {

// Where a run stops to let its caller look at the film: after 1, 2, 4, … passes, at given
// pass counts, or only at the end. A time-budget run also stops after every call that
// sizes its passes from the rate (they are few), so that its last checkpoints bracket the
// budget; the end is always a checkpoint.
class CheckpointSchedule {
 public:
  static CheckpointSchedule doubling();
  static CheckpointSchedule at(std::set<uint64_t> passes);
  static CheckpointSchedule final_only();

  // The first checkpoint after `passes`, or UINT64_MAX when none comes before the end.
  uint64_t next_after(uint64_t passes) const;
  bool final_only_schedule() const { return kind_ == Kind::FinalOnly; }

 private:
  enum class Kind { Doubling, Explicit, FinalOnly } kind_ = Kind::FinalOnly;
  std::set<uint64_t> passes_;
};

// The state of a run at a checkpoint.
struct RenderProgress {
  uint64_t passes = 0;
  uint64_t advance_calls = 0;
  double prepare_seconds = 0.0;
  double render_seconds = 0.0;  // all advance calls so far
  double total_seconds() const { return prepare_seconds + render_seconds; }
};

class ProgressMeter;

class RenderSession {
 public:
  // `threads` 0: every hardware thread. The film has the camera's resolution.
  RenderSession(const SceneView& view, std::unique_ptr<Algorithm> algorithm, int threads);
  ~RenderSession();
  RenderSession(const RenderSession&) = delete;
  RenderSession& operator=(const RenderSession&) = delete;

  int threads() const { return threads_; }

  // Reports prepare and every advance call to `meter` (which must outlive the session's
  // run), and keeps the calls short (see the top of this file). Not for the matrix, check
  // or stress, whose call sizes are part of what they record.
  void show_progress(ProgressMeter* meter) { meter_ = meter; }

  // Timed as the render's prepare phase.
  void prepare(const Settings& settings, uint64_t seed);

  // Advances until the budget is spent, calling `on_checkpoint` (outside the timed region)
  // at the schedule's checkpoints and at the end.
  using CheckpointCallback = std::function<void(const RenderProgress&, const Film&)>;
  void run(const Budget& budget, const CheckpointSchedule& schedule,
           const CheckpointCallback& on_checkpoint = {});

  const RenderProgress& progress() const { return progress_; }
  const Film& film() const { return film_; }
  Film take_film() { return std::move(film_); }
  uint64_t nonfinite_samples() const { return film_.total_nonfinite_samples(); }
  nlohmann::json stats() const { return algorithm_->stats(); }

 private:
  void advance(uint64_t passes);
  // The most passes of one call while shown on a meter: about a quarter second of work, and
  // at most 1% of a sample budget.
  uint64_t shown_call_passes(const Budget& budget) const;

  std::unique_ptr<tbb::global_control> parallelism_;
  int threads_ = 0;
  std::unique_ptr<Algorithm> algorithm_;
  const SceneView& view_;
  Film film_;
  RenderProgress progress_;
  bool prepared_ = false;
  ProgressMeter* meter_ = nullptr;
};

}  // namespace gibench
