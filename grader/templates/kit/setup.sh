#!/usr/bin/env bash
# Gradescope runs this once when the autograder is built.
set -eu
apt-get update
DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends {{ packages }}
chmod +x /autograder/source/bin/grade /autograder/source/run_autograder
/autograder/source/bin/grade --version
