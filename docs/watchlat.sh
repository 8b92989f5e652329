#!/bin/bash
# Save-to-verdict latency of grade watch: N saves of a task's first student file.
t=$1; f=$2; n=${3:-6}
d=/tmp/wl-$t; rm -rf $d /tmp/wl-out-$t; mkdir -p $d; cp reference_shaders/*.glsl $d/
timeout 120 ./target/release/grade watch $t --goldens --shaders $d --out /tmp/wl-out-$t > /tmp/wl-$t.log 2>&1 &
pid=$!
for i in $(seq 60); do grep -q "^watching" /tmp/wl-$t.log && break; sleep 0.5; done
for i in $(seq $n); do echo "// save $i" >> $d/$f; sleep 2.5; done
kill $pid; grep "──" /tmp/wl-$t.log
