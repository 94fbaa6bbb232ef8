// Multi-object tracking metrics on 3D positions: CLEAR MOT (Bernardin &
// Stiefelhagen 2008) with fragmentations and mostly-tracked / partly-tracked
// / mostly-lost counts (Li, Huang & Nevatia 2009), identity F1 (Ristani et
// al. 2016) and position RMSE. Paper eq. 11 is MOTA.
//
// Frames are the distinct times of the ground truth and the tracks. In each
// frame a target and a track may correspond when their distance is at most
// threshold_m. The correspondences of the previous frame's mapping M(t-1)
// are kept while the track is present and within the threshold, even when
// another track has come closer: CLEAR MOT rewards a tracker for holding on
// to a target, not for the nearest guess. Only M(t-1) is carried over: a
// target missed or absent in the previous frame has no correspondence to
// keep (Bernardin & Stiefelhagen's mapping procedure; py-motmetrics agrees).
// The remaining targets and tracks are matched by an assignment that has the
// most pairs and, among those, the least total distance (lib/assign). A
// target matched to a track other than the one it was last matched to (in
// any earlier frame, however long ago) is an identity switch.
#ifndef UAVTRACK_EVAL_MOT_METRICS_H_
#define UAVTRACK_EVAL_MOT_METRICS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/ground_truth.h"
#include "lib/core/track_estimate.h"

namespace uavtrack::eval {

struct MotOptions {
  // Default 2 m: about four times the 450 mm target's size and ten times the
  // tracker's measurement sigma, and the distance the detection metrics use,
  // so a track counts when it is where a detection would count.
  double threshold_m = 2.0;
  // Which track statuses are hypotheses. Default: confirmed only; tentative
  // tracks are not yet reported as targets and dormant ones are not updated.
  // Rows of other statuses are ignored entirely (they are neither matches nor
  // false positives, and their times add no frames).
  bool count_tentative = false;
  bool count_dormant = false;
  // Whether ground-truth rows with visible = 0 count as targets. Default yes:
  // a target the sensor cannot see is still a target the system misses.
  // When no, such rows are ignored as if absent (a track on them is a false
  // positive), though their times still count as frames.
  bool count_invisible_truth = true;
};

struct MotMetrics {
  int64_t frames = 0;
  int64_t gt = 0;            // target-frames counted
  int64_t matches = 0;       // target-frames with a corresponding track
  int64_t false_positives = 0;  // counted track rows without a target
  int64_t misses = 0;        // false negatives: gt - matches
  int64_t id_switches = 0;
  // Maximal runs of a target's frames in which it is unmatched, with a
  // matched frame of that target before and after (frames without the target
  // neither break nor make a run): a tracked span interrupted, then resumed.
  int64_t fragmentations = 0;
  double mota = 0.0;         // 1 - (FN + FP + IDSW) / GT (eq. 11); 0 when GT is 0
  double motp_m = 0.0;       // mean distance of the matches (m, lower is better); 0 without matches
  double rmse_m = 0.0;       // root mean square distance of the matches (m); 0 without matches
  int64_t targets = 0;       // distinct target ids with a counted row
  int64_t mostly_tracked = 0;   // matched in >= 80 % of the target's frames
  int64_t partly_tracked = 0;
  int64_t mostly_lost = 0;      // matched in < 20 % (py-motmetrics, Li et al.)
  // Identity metrics: one global one-to-one mapping of target ids to track
  // ids maximising IDTP, the target-frames where the target's mapped track is
  // present and within the threshold (whatever the frame's CLEAR MOT
  // matching). IDFN = gt - IDTP, IDFP = counted track rows - IDTP.
  int64_t idtp = 0;
  int64_t idfp = 0;
  int64_t idfn = 0;
  double idf1 = 0.0;  // 2 IDTP / (2 IDTP + IDFP + IDFN); 0 when both sets are empty
};

// A target and the track CLEAR MOT's matching gave it in one frame.
struct MotCorrespondence {
  int64_t t_ns = 0;
  int64_t target_id = 0;
  int64_t track_id = 0;
};

// `truth` and `tracks` in any order. InvalidArgument for a threshold that is
// not finite and > 0, a non-finite position, or a target or track id that
// appears twice in one frame (checked on every row, counted or not).
// `correspondences`, when given, is cleared first and then, on success,
// holds every frame's matched pairs, by time and then by target id.
absl::StatusOr<MotMetrics> EvaluateMot(const std::vector<TargetTruth>& truth,
                                       const std::vector<TrackEstimate>& tracks,
                                       const MotOptions& options = {},
                                       std::vector<MotCorrespondence>* correspondences = nullptr);

// The metrics as "key value" lines, one per field, in declaration order, the
// key the field's name: "mota 0.750000". Counts as integers, the rest with
// six decimals.
std::string FormatMotMetrics(const MotMetrics& metrics);

}  // namespace uavtrack::eval

#endif  // UAVTRACK_EVAL_MOT_METRICS_H_
