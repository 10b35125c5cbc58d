#!/usr/bin/env bash
# Batch and farm benchmark (prints figures, asserts nothing; docs/farm.md):
#  1. the per-frame overhead of a 20-frame sequence (the smoke scene with a 200k-triangle
#     mesh added, one .vdb per frame): load + build + write against the render time,
#     once with the mesh shared by every frame (its ray caster built once) and once with
#     a mesh file per frame (built every frame);
#  2. a 4-shard render on the local single-node Slurm (test/support/slurm-local, needs
#     root) against the one-process render of the same image on this machine.
#
#   bench/farm_bench.sh [BUILD_DIR]     (default: build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
bin="$build/apps"
work="$(mktemp -d /tmp/mlt-farm-bench.XXXXXX)"
trap '"$root/test/support/slurm-local" stop "$work/slurm" >/dev/null 2>&1 || true' EXIT
cd "$work"
frames=20

# The frames' volumes (copies of the shipped smoke) and a 200k-triangle sphere mesh.
for f in $(seq 0 $((frames - 1))); do
  cp "$root/vdb_assets/smoke.vdb" "$(printf 'smoke.%04d.vdb' "$f")"
done
python3 - <<'EOF'
import math
n, m = 500, 200  # longitude x latitude: 2 * 500 * 200 = 200k triangles
with open("mesh.obj", "w") as f:
    for j in range(m + 1):
        th = math.pi * j / m
        for i in range(n):
            ph = 2 * math.pi * i / n
            f.write("v %.6f %.6f %.6f\n" % (0.75 + 0.2 * math.sin(th) * math.cos(ph),
                                            0.2 + 0.2 * math.cos(th),
                                            0.2 * math.sin(th) * math.sin(ph)))
    for j in range(m):
        for i in range(n):
            a, b = j * n + i + 1, j * n + (i + 1) % n + 1
            f.write("f %d %d %d\nf %d %d %d\n" % (a, b, b + n, a, b + n, a + n))
EOF
for f in $(seq 0 $((frames - 1))); do cp mesh.obj "mesh.$f.obj"; done
make_scene() {  # name, mesh file
  python3 - "$root/scenes/smoke.json" "$1" "$2" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["media"][0]["file"] = "smoke.{frame:04}.vdb"
d["shapes"].append({"type": "obj", "file": sys.argv[3], "material": "white"})
d["film"] = {"width": 64, "height": 64}
d["render"]["spp"] = 4
d["render"]["frames"] = "0-%d" % 19
json.dump(d, open(sys.argv[2], "w"), indent=1)
EOF
}
make_scene shared.json mesh.obj
make_scene rebuilt.json 'mesh.{frame}.obj'

sequence() {  # scene
  local log="$1.log"
  "$bin/mlt-render" "$1" --threads 2 >"$log" 2>&1
  python3 - "$1" "$log" <<'EOF'
import os, re, subprocess, sys
scene, log = sys.argv[1], sys.argv[2]
stem = scene[:-5]
rows = [float(x) for x in re.findall(r"frame \d+: done \(([\d.]+) s\)", open(log).read())]
render, build = [], []
for f in range(len(rows)):
    text = subprocess.run([os.environ["IMGTOOL"], "stats", "--metadata",
                           "%s.%04d.exr" % (stem, f)], capture_output=True, text=True).stdout
    render.append(float(re.search(r"meta mlt/render_time_s: ([\d.]+)", text).group(1)))
    build.append(float(re.search(r"meta mlt/scene_build_time_s: ([\d.]+)", text).group(1)))
n = len(rows)
tot, ren, bld = sum(rows), sum(render), sum(build)
print("  %-12s %2d frames: %.3f s a frame, render %.3f s, scene build (.vdb load, ray caster) %.3f s "
      "(first %.3f, rest %.3f), other (parse, checks, write) %.3f s; "
      "overhead %.1f%% of the render" %
      (scene, n, tot / n, ren / n, bld / n, build[0], sum(build[1:]) / (n - 1),
       (tot - ren - bld) / n, 100 * (tot - ren) / ren))
EOF
}
export IMGTOOL="$bin/mlt-imgtool"
echo "frame sequence (smoke + 200k-triangle mesh, 64x64, 4 spp, 2 threads):"
sequence shared.json
sequence rebuilt.json

# 2. Slurm: 4 shards of one image against one process, wall time from submit to merge.
python3 - "$root/scenes/fog-room.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["film"] = {"width": 96, "height": 96}
d["render"]["spp"] = 1024
json.dump(d, open("fog.json", "w"), indent=1)
EOF
t0=$(date +%s.%N)
"$bin/mlt-render" fog.json --threads 2 -q -o one.exr
t1=$(date +%s.%N)
if "$root/test/support/slurm-local" start "$work/slurm" >/dev/null 2>slurm.err; then
  export SLURM_CONF="$work/slurm/slurm.conf"
  t2=$(date +%s.%N)
  "$root/scripts/slurm/mlt-submit" --shards 4 --cpus 1 --bin "$bin" fog.json \
    -o sharded.exr >/dev/null
  for _ in $(seq 1200); do
    [[ -z "$(squeue -h -t PD,R,CG -o %i)" ]] && break
    sleep 0.25
  done
  t3=$(date +%s.%N)
  same=$("$bin/mlt-imgtool" diff one.exr sharded.exr 2>&1 | head -1 || true)
  python3 -c "
a, b = $t1 - $t0, $t3 - $t2
print('slurm, fog-room 96x96 1024 spp: one process (2 threads) %.2f s wall; 4 shards '
      '(1 CPU each, on this 2-core node) + merge %.2f s wall, ratio %.2f' % (a, b, b / a))"
  echo "  merged vs one process: $same"
else
  echo "slurm: could not start a local Slurm (root and slurm-wlm needed):"
  cat slurm.err
fi
