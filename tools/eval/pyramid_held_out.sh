#!/usr/bin/env bash
# The N learners (n-rbf, n-cnn) scored on a scenario their offline model never
# saw. The shipped models/pyramid_model.pb is trained on the five scenarios
# `farsight eval appearance --sim` scores, so its default weights know the
# test course; N's own defaults came from other logfiles. Here each scenario
# is scored with a model trained on the other four (farsight-train-pyramid,
# same seed and settings as `make models`), with online learning on (the
# learner as shipped) and off (`epochs_per_frame: 0`: the defaults alone, N
# Fig. 8's "default weights, online learning off"), with online learning
# from the simulator's truth inside the near range instead of the height
# rule (`NAME/truth-labels`: perfect near-range labels), h+n-cnn (the
# service's default learner) with the held-out n-cnn, and h+n-rbf (the
# default until session 20) with the held-out n-rbf taught by the geometry
# cells (`supervision: cells`).
# Prints the eval's key=value lines of the 12-40 m band, each prefixed with
# `held_out=SCENARIO`, and last, per learner, the mean balanced error over
# the scenarios.
#
# usage: tools/eval/pyramid_held_out.sh [BIN_DIR] [WORK_DIR] [SCENARIO ...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${1:-$root/build/default/bin}"
work="${2:-$root/build/held-out}"
shift $(( $# < 2 ? $# : 2 ))
all=(open_field forest_path culdesac tall_grass slopes)  # farsight-train-pyramid's default set
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=("${all[@]}")
for tool in farsight farsight-train-pyramid; do
  [ -x "$bin/$tool" ] || { echo "$bin/$tool not built (make build)" >&2; exit 1; }
done
mkdir -p "$work"

lines="$work/lines.txt"
: >"$lines"
# scoreBand SCENARIO LEARNER_SUFFIX LOG EVAL_ARGS...: one eval at the live
# service's resolution and rate (as the README's tables); its 12-40 m lines,
# prefixed with the scenario and each learner name suffixed, go to stdout and
# $lines.
scoreBand() {
  local s="$1" suffix="$2" log="$3"
  shift 3
  "$bin/farsight" eval appearance --sim "$s" --width 320 --height 240 --rate 5 --seconds 20 "$@" 2>"$log" |
    grep ' band=12-40 ' | grep 'learner=' | sed "s/^/held_out=$s /; s|learner=\([^ ]*\)|learner=\1$suffix|" |
    tee -a "$lines" || { echo "held_out=$s: the eval failed, see $log" >&2; exit 1; }
}
for s in "${scenarios[@]}"; do
  others=$(printf '%s\n' "${all[@]}" | grep -vx "$s" | paste -sd, -)
  model="$work/pyramid_without_$s.pb"
  # Trained afresh each run (30 s), so a changed trainer is never scored by a stale model.
  echo "held_out=$s training=$others model=$model" >&2
  "$bin/farsight-train-pyramid" --seed 7 --scenarios "$others" --out "$model" >"$work/train_$s.log" 2>&1 ||
    { echo "held_out=$s: training failed, see $work/train_$s.log" >&2; exit 1; }
  scoreBand "$s" "" "$work/eval_$s.log" \
    --learner n-rbf n-cnn n-rbf@offline n-cnn@offline h+n-rbf h+n-cnn \
    --set n-rbf.model_path="$model" --set n-cnn.model_path="$model" \
    --set n-rbf@offline.model_path="$model" --set n-cnn@offline.model_path="$model" \
    --set n-rbf@offline.epochs_per_frame=0 --set n-cnn@offline.epochs_per_frame=0 \
    --set h+n-rbf.n-rbf.model_path="$model" --set h+n-rbf.n-rbf.supervision=cells \
    --set h+n-cnn.n-cnn.model_path="$model"
  # The same N learners taught by the truth inside the near range instead of
  # the height rule (`--labels truth`): what the learner does with perfect
  # labels (so none is dropped for its stereo range error either).
  scoreBand "$s" /truth-labels "$work/eval_truth_$s.log" --labels truth \
    --learner n-rbf n-cnn --set n-rbf.model_path="$model" --set n-cnn.model_path="$model" \
    --set n-rbf.label_certainty.disparity_sigma_px=0 --set n-cnn.label_certainty.disparity_sigma_px=0
done
# Mean over the scenarios of each learner's balanced error (a scenario where
# a learner has no labelled band counts as missing, not as zero).
awk '{
  for (i = 1; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] }
  if (v["balanced_error"] != "nan") { sum[v["learner"]] += v["balanced_error"]; n[v["learner"]]++ }
} END {
  for (l in sum) printf "held_out=mean learner=%s band=12-40 balanced_error=%.4f scenarios=%d\n", l, sum[l] / n[l], n[l]
}' "$lines" | sort
