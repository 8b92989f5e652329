#!/usr/bin/env bash
# {{ engine }}: grades {{ submission }} with `grade batch` (the same code path as a local batch)
# and writes {{ results }}. The roots can be moved for testing:
# {{ root_variable }} (default {{ default_root }}) and GRADE_KIT (default: this script's folder).
set -u
ROOT="$(printenv {{ root_variable }})"
ROOT="${ROOT:-{{ default_root }}}"
KIT="${GRADE_KIT:-$(cd "$(dirname "$0")" && pwd)}"
WORK="$(mktemp -d)"
mkdir -p "$WORK/class/submission" "$ROOT/{{ results_dir }}"
# cp -R copies symbolic links as links; grade batch refuses them without reading them.
cp -R "$ROOT/{{ submission }}/." "$WORK/class/submission/" 2>/dev/null || true
"$KIT/bin/grade" batch "$WORK/class" --out "$WORK/out" --data "$KIT/grader" --goldens \
    --timeout "${GRADE_TIMEOUT:-30}" --jobs "${GRADE_JOBS:-2}" > "$WORK/batch.log" 2>&1
status=$?
if [ -f "$WORK/out/{{ export }}/submission/results.json" ]; then
  cp "$WORK/out/{{ export }}/submission/results.json" "$ROOT/{{ results }}"
else
  # JSON strings may hold no quote, backslash or control character: they are replaced.
  message="The grader could not run (exit $status): $(tail -n 3 "$WORK/batch.log" | tr '\n\t"\\' "  '/" | tr -d '\000-\037\177')"
{%- if engine == "Gradescope" %}
  printf '{"score": 0, "output": "%s", "visibility": "visible", "tests": []}\n' "$message" > "$ROOT/{{ results }}"
{%- else %}
  printf '{"gradable": false, "score": 0, "message": "%s", "tests": []}\n' "$message" > "$ROOT/{{ results }}"
{%- endif %}
fi
