#!/usr/bin/env bash
# The calibration chain end to end, fed into the scene pipeline:
#   render a ChArUco board -> synthetic calibration images -> intrinsics -> hand-eye (eye-to-hand)
#   -> three-camera extrinsics -> a table scene rendered with the rig's TRUE poses -> tangent scene
#   run with the CALIBRATED cameras. Usage: bash tools/demo_calib_scene.sh [OUT_DIR] [TANGENT]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-calib_demo}
T=${2:-$here/build/tools/tangent}
rm -rf "$out" && mkdir -p "$out" && cd "$out"

"$T" calib board --type charuco --squares 9x7 --square-size 0.03 --marker-size 0.022 -o board.png
"$T" calib synth --board board.yaml -o calib_data --seed 1
"$T" calib intrinsics --images calib_data/intrinsics --board board.yaml -o cam0.yaml
"$T" calib handeye --images calib_data/handeye --poses calib_data/handeye/poses.yaml --intrinsics cam0.yaml \
  --board board.yaml --setup eye-to-hand --method all -o handeye.yaml
"$T" calib extrinsics --cameras cam0,cam1,cam2 --images calib_data/extrinsics \
  --intrinsics cam0.yaml,calib_data/extrinsics/cam1.yaml,calib_data/extrinsics/cam2.yaml \
  --board board.yaml --handeye handeye.yaml -o calibrated_cameras.yaml

# a table in front of the rig, rendered with the true camera poses of the synthetic data
python3 - <<'PY'
truth = open('calib_data/extrinsics_truth.yaml').read()
cams = truth[truth.index('cameras:') + len('cameras:\n'):truth.index('frames:')]
open('table.render.yaml', 'w').write('''format: tangent/render
version: 1
seed: 3
frames: 1
table: {height: 0.0, center: [2.2, 0.45], size: [0.9, 0.9], thickness: 0.04, checker: 0.1}
floor: {height: -0.75}
cameras:
''' + cams + '''objects:
  - {id: 1, name: apple, role: target, shape: sphere, radius: 0.04, pose: {x: 2.15, y: 0.45}}
  - {id: 2, name: box, shape: box, size: [0.16, 0.10, 0.12], pose: {x: 2.3, y: 0.3, yaw_deg: 30}}
  - {id: 3, name: can, shape: cylinder, radius: 0.033, height: 0.12, pose: {x: 2.05, y: 0.6}}
  - {id: 4, name: tea_box, shape: box, size: [0.08, 0.06, 0.1], pose: {x: 2.35, y: 0.62, yaw_deg: -20}}
noise:
  depth_sigma: {a: 0.0008, b: 0.0025}
  dropout: 0.01
  edges: {threshold: 0.02, width_px: 1, flying_probability: 0.4, dropout: 0.25}
  depth_range: [0.25, 4.0]
''')
PY
"$T" render table.render.yaml -o table_scene

# the pipeline sees the calibrated cameras, not the true ones
python3 - <<'PY'
calibrated = open('calibrated_cameras.yaml').read()
cams = calibrated[calibrated.index('cameras:'):calibrated.index('frames:')]
scene = open('table_scene/scene.yaml').read()
open('table_scene/scene.yaml', 'w').write(scene[:scene.index('cameras:')] + cams + scene[scene.index('frames:'):])
PY
"$T" validate table_scene
"$T" scene table_scene -o constraints.yaml --report report
echo "true boxes (table_scene/ground_truth.yaml): box 160 x 100 x 120 mm, can 66 x 66 x 120 mm, tea_box 80 x 60 x 100 mm"
