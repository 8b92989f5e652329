#!/usr/bin/env bash
# The Gradescope bundle on an old base image (issue 16, item 9), as run on 2026-12-19:
# build `grade` for glibc 2.27 with zig, check its symbols, bundle it, and grade the
# reference and the skeletons with run_autograder inside a Debian 11 root filesystem
# (glibc 2.31, Mesa 20.3). Needs root (debootstrap, mount, chroot) and the package
# registries (PyPI for zig, Debian for the root filesystem). Run from the repository root.
set -euo pipefail
pip install --quiet ziglang cargo-zigbuild
cargo zigbuild --release --target x86_64-unknown-linux-gnu.2.27 -p grade --target-dir /tmp/zig-target
binary=/tmp/zig-target/x86_64-unknown-linux-gnu/release/grade
newest=$(objdump -T "$binary" | grep -o 'GLIBC_[0-9.]*' | sort -t. -k2 -n -u | tail -1)
echo "newest glibc symbol: $newest"
[ "$newest" = GLIBC_2.27 ] || [ "$(printf '%s\n' "$newest" GLIBC_2.27 | sort -V | tail -1)" = GLIBC_2.27 ]
"$binary" kit --gradescope /tmp/gs.zip
root=/tmp/bullseye
[ -d "$root/usr" ] || debootstrap --variant=minbase \
  --include=mesa-vulkan-drivers,libegl1,libegl-mesa0,libgl1-mesa-dri bullseye "$root" http://deb.debian.org/debian
mountpoint -q "$root/proc" || mount -t proc proc "$root/proc"
mountpoint -q "$root/dev" || mount --bind /dev "$root/dev"
rm -rf "$root/autograder" && mkdir -p "$root/autograder/source" "$root/autograder/submission" "$root/autograder/results"
python3 -c "import zipfile, sys; zipfile.ZipFile('/tmp/gs.zip').extractall(sys.argv[1])" "$root/autograder/source"
chmod +x "$root/autograder/source/run_autograder" "$root/autograder/source/bin/grade"
for submission in reference_shaders student_shaders; do
  rm -f "$root"/autograder/submission/* && cp "$submission"/*.glsl "$root/autograder/submission/"
  chroot "$root" /bin/sh -c 'cd /autograder/source && ./run_autograder' >/dev/null 2>&1 || true
  python3 -c "import json, sys; d = json.load(open(sys.argv[1])); print(sys.argv[2], d['score'], len(d['tests']))" \
    "$root/autograder/results/results.json" "$submission"
done
