#!/usr/bin/env bash
# Writes the JSON verdict of a verification run to standard output: one entry per CTest test
# (from CTest's JUnit files, kind "program") and one per GoogleTest case (kind "case"; each
# rapidcheck property is one) of the property programs
# (from their --gtest_output XML files, written by nightly.sh), each with its status and time;
# the rapidcheck seed and sample count of the run at the top.
#   usage: verdict.sh JUNIT_DIR GTEST_DIR SEED SAMPLES
# A test counts as failed when its JUnit status is "fail" or its GoogleTest case has a <failure>.
set -euo pipefail
junit_dir=$1 gtest_dir=$2 seed=$3 samples=$4

# One JSON object per <testcase>; FILE-level field `suite`. Attributes are read from the
# opening tag; a case fails if its tag says status="fail" or a <failure> follows before its end.
cases() {
  local kind=$1 f=$2
  awk -v kind="$kind" -v suite="$(basename "$f" .xml)" '
    function attr(s, key,   m) {
      if (match(s, key "=\"[^\"]*\"")) { m = substr(s, RSTART + length(key) + 2, RLENGTH - length(key) - 3); return m }
      return ""
    }
    function esc(s) { gsub(/\\/, "\\\\", s); gsub(/"/, "\\\"", s); return s }
    function emit() {
      t = time == "" ? "0" : time
      printf "{\"kind\": \"%s\", \"suite\": \"%s\", \"name\": \"%s\", \"status\": \"%s\", \"seconds\": %s}\n",
             kind, esc(suite), esc(name), failed ? "failed" : (skipped ? "skipped" : "passed"), t
      open = 0
    }
    /<testcase / {
      name = attr($0, "name"); cls = attr($0, "classname"); time = attr($0, "time")
      if (kind == "case" && cls != "") name = cls "." name
      st = attr($0, "status"); failed = (st == "fail"); skipped = (st == "notrun" || st == "disabled")
      open = 1
      if ($0 ~ /\/>[[:space:]]*$/) emit()
      next
    }
    open && /<failure/ { failed = 1 }
    open && /<\/testcase>/ { emit() }
  ' "$f"
}

entries=()
for f in "$junit_dir"/junit*.xml; do
  [ -f "$f" ] || continue
  while IFS= read -r line; do entries+=("$line"); done < <(cases program "$f")
done
if [ -d "$gtest_dir" ]; then
  for f in "$gtest_dir"/*.xml; do
    [ -f "$f" ] || continue
    while IFS= read -r line; do entries+=("$line"); done < <(cases case "$f")
  done
fi
failed=0
for e in "${entries[@]}"; do
  case "$e" in *'"status": "failed"'*) failed=$((failed + 1)) ;; esac
done
echo "{"
echo "  \"seed\": $seed,"
echo "  \"samples_per_property\": $samples,"
echo "  \"passed\": $([ "$failed" = 0 ] && [ "${#entries[@]}" -gt 0 ] && echo true || echo false),"
echo "  \"failed\": $failed,"
echo "  \"tests\": ["
for i in "${!entries[@]}"; do
  sep=","
  [ "$i" = $((${#entries[@]} - 1)) ] && sep=""
  echo "    ${entries[$i]}$sep"
done
echo "  ]"
echo "}"
