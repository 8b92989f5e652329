#!/bin/bash
# Three builds side by side, in alternating rounds (docs/performance.md, "Shared stages").
# usage: docs/timeit.sh ROUNDS TASK...   (from the repository root)
#   old:  /tmp/grade-base (an earlier build's target/release/grade) with /tmp/grader-old
#         (a copy of grader/ with `scenes = ["lab"]` and no [[varyings]])
#   base: /tmp/grade-base with grader/
#   new:  ./target/release/grade with grader/
# Prints: round config task exit-code seconds
R=$1; shift
for r in $(seq $R); do for cfg in old base new; do for t in "$@"; do
  case $cfg in old) b=/tmp/grade-base; d=/tmp/grader-old;; base) b=/tmp/grade-base; d=grader;; new) b=./target/release/grade; d=grader;; esac
  s=$(date +%s.%N); $b $t --data $d --shaders reference_shaders --goldens --out /tmp/go >/dev/null 2>&1; rc=$?
  e=$(date +%s.%N); echo "$r $cfg $t $rc $(echo "$e - $s" | bc)"; done; done; done
