#!/bin/sh
# Regenerates the calibrations that the demonstration and the tracking figures track with. They are
# estimated, as on a real cell, from the synthetic grid capture of the true cell (thesis §4.2,
# §5.2.1): the robot carries one LED through the 605 nodes of its workspace, the true cameras
# (cell-true*.yaml, lens distortion included) take one image per node, and calibrate-grid.yaml
# fits the cameras to the images and the nodes the robot reports. Tracking never reads the truth.
#
#   demonstrator-estimated.yaml        estimated from the capture of cell-true.yaml
#   demonstrator-4cam-estimated.yaml   estimated from the capture of cell-true-4cam.yaml
# (each with its hold-out evaluation, <name>.report.txt, beside it)
#
# Usage: sh pipelines/rigs/make_estimated_rig.sh [MIMIC [OUT_DIR [NAME]]]
#   MIMIC    the mimic command (default: build/bin/mimic)
#   OUT_DIR  where the files are written (default: this folder)
#   NAME     only this one: demonstrator-estimated or demonstrator-4cam-estimated (default: both)
# The capture is seeded, so a re-run writes the same calibrations.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
pipelines=$(dirname "$here")
mimic=${1:-build/bin/mimic}
out=${2:-$here}
only=${3:-}
case "$only" in
  "" | demonstrator-estimated | demonstrator-4cam-estimated) ;;
  *)
    echo "make_estimated_rig.sh: unknown calibration '$only' (demonstrator-estimated or demonstrator-4cam-estimated)" >&2
    exit 2
    ;;
esac
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT INT TERM

# estimate TRUE_RIG OUTPUT_NAME CAMERAS
estimate() {
  if [ -n "$only" ] && [ "$only" != "$2" ]; then return 0; fi
  cap="$work/$2"
  "$mimic" run "$pipelines/render-calibration-grid.yaml" --quiet \
    --set "true_rig.calibration=$here/$1" --set "frames.dir=$cap" \
    --set "source.write_grid=$cap/grid.csv" \
    --set "source.write_calibration=$cap/calibration-true.yaml" \
    --set "truth.path=$cap/truth.csv"
  globs=""
  i=0
  while [ "$i" -lt "$3" ]; do
    globs="$globs${globs:+,}$cap/cam$i/*.png"
    i=$((i + 1))
  done
  "$mimic" run "$pipelines/calibrate-grid.yaml" --quiet --set "source.paths=$globs" \
    --set "grid.path=$cap/grid.csv" --set "out.path=$out/$2.yaml"
  # The report names the capture it read; the capture is temporary, its name here is not.
  sed -i "s|$work/||g" "$out/$2.report.txt"
  echo "wrote $out/$2.yaml from the grid capture of $1"
}

estimate cell-true.yaml demonstrator-estimated 2
estimate cell-true-4cam.yaml demonstrator-4cam-estimated 4
