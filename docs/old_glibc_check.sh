#!/usr/bin/env bash
# The Gradescope bundle on an old base image (issue 16, item 9): build `grade` for glibc
# 2.27 with zig, check its symbols, bundle it, and grade the reference and the skeletons
# with run_autograder inside a Debian 11 root filesystem (glibc 2.31, Mesa 20.3). Fails
# unless the binary needs nothing newer than GLIBC_2.27 and the reference earns every
# point there while the skeletons earn none. Needs root (debootstrap, mount, chroot) and
# the package registries (PyPI for zig, Debian for the root filesystem). Run from the
# repository root. PROFILE picks the cargo profile (CI takes `glibc-check`, optimised
# less, to build faster: the symbols a binary needs come from the linker, not from the
# optimiser).
set -euo pipefail
profile=${PROFILE:-release}
work=${GLIBC_CHECK_DIR:-/tmp/glibc-check}
mkdir -p "$work"
# zig and cargo-zigbuild from PyPI, in a venv of their own, pinned (a new zig can change
# what links); installed once.
export PATH="$work/venv/bin:$PATH"
if [ ! -x "$work/venv/bin/cargo-zigbuild" ]; then
  python3 -m venv "$work/venv"
  "$work/venv/bin/pip" install --quiet ziglang==0.17.1 cargo-zigbuild==0.24.1
fi
cargo zigbuild --profile "$profile" --target x86_64-unknown-linux-gnu.2.27 -p grade \
  --target-dir "$work/target"
binary="$work/target/x86_64-unknown-linux-gnu/$profile/grade"
newest=$(objdump -T "$binary" | grep -o 'GLIBC_[0-9.]*' | sort -V -u | tail -1)
echo "newest glibc symbol: $newest"
if [ "$(printf '%s\n' "$newest" GLIBC_2.27 | sort -V | tail -1)" != GLIBC_2.27 ]; then
  echo "error: $binary needs $newest, newer than GLIBC_2.27" >&2
  exit 1
fi
"$binary" kit --gradescope "$work/gs.zip"
root="$work/bullseye"
if [ ! -e "$root/.complete" ]; then
  # A root an interrupted debootstrap left is begun again.
  rm -rf "$root"
  debootstrap --variant=minbase \
    --include=mesa-vulkan-drivers,libegl1,libegl-mesa0,libgl1-mesa-dri bullseye "$root" http://deb.debian.org/debian
  touch "$root/.complete"
fi
# Unmounted however the script ends, before anything could remove the folder.
trap 'umount -l "$root/dev" 2>/dev/null; umount -l "$root/proc" 2>/dev/null; true' EXIT
mountpoint -q "$root/proc" || mount -t proc proc "$root/proc"
mountpoint -q "$root/dev" || mount --bind /dev "$root/dev"
rm -rf "$root/autograder" && mkdir -p "$root/autograder/source" "$root/autograder/submission" "$root/autograder/results"
python3 -c "import zipfile, sys; zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])" "$work/gs.zip" "$root/autograder/source"
chmod +x "$root/autograder/source/run_autograder" "$root/autograder/source/bin/grade"
for submission in reference_shaders student_shaders; do
  rm -f "$root"/autograder/submission/* "$root"/autograder/results/*
  cp "$submission"/*.glsl "$root/autograder/submission/"
  chroot "$root" /bin/sh -c 'cd /autograder/source && ./run_autograder' >"$work/$submission.log" 2>&1 || true
  python3 - "$root/autograder/results/results.json" "$submission" <<'EOF' || { tail -40 "$work/$submission.log"; exit 1; }
import json, sys
results = json.load(open(sys.argv[1]))
score, tests = results["score"], results["tests"]
passed = sum(t["status"] == "passed" for t in tests)
print(f"{sys.argv[2]}: score {score}, {passed} of {len(tests)} tests passed")
if sys.argv[2] == "reference_shaders" and (not tests or passed != len(tests)):
    sys.exit("error: the reference does not pass every test on Debian 11")
if sys.argv[2] == "student_shaders" and (not tests or score != 0):
    sys.exit("error: the skeletons earn points on Debian 11, or no test ran")
EOF
done
