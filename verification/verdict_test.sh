#!/usr/bin/env bash
# verdict.sh on fixtures: a CTest JUnit file with a passing and a failing test, and a real
# GoogleTest XML written by a test program (every case passing) plus a fixture with a failing
# property; the verdict must be valid JSON (parsed by CMake's string(JSON)) with the right
# counts, names and statuses, and "passed": true only when nothing failed.
#   usage: verdict_test.sh VERDICT_SH GTEST_PROGRAM WORK_DIR
set -euo pipefail
verdict=$1 program=$2 work=$3
rm -rf "$work" && mkdir -p "$work/j" "$work/g"
cat > "$work/j/junit.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="(empty)" tests="2" failures="1">
	<testcase name="test_a.nightly" classname="test_a.nightly" time="1.5" status="run">
		<system-out>nightly rapidcheck seed: 7</system-out>
	</testcase>
	<testcase name="fuzz_b" classname="fuzz_b" time="600.25" status="fail">
		<failure message="Failed"/>
	</testcase>
</testsuite>
XML
"$program" --gtest_output="xml:$work/g/real.xml" > /dev/null 2>&1
real_cases=$(grep -c '<testcase ' "$work/g/real.xml")
check() {  # FILE EXPECTED_PASSED EXPECTED_FAILED EXPECTED_TESTS
  cat > "$work/check.cmake" <<'CMAKE'
cmake_minimum_required(VERSION 3.19)
file(READ "${FILE}" json)
string(JSON passed GET "${json}" passed)
string(JSON failed GET "${json}" failed)
string(JSON seed GET "${json}" seed)
string(JSON n LENGTH "${json}" tests)
if(NOT passed STREQUAL PASSED OR NOT failed EQUAL FAILED OR NOT n EQUAL TESTS OR NOT seed EQUAL 42)
  message(FATAL_ERROR "verdict ${FILE}: passed ${passed} failed ${failed} tests ${n} seed ${seed}; expected ${PASSED} ${FAILED} ${TESTS} 42")
endif()
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${json}" tests ${i} name)
  string(JSON status GET "${json}" tests ${i} status)
  string(JSON seconds GET "${json}" tests ${i} seconds)
  if(name STREQUAL "fuzz_b" AND FAILED GREATER 0 AND NOT status STREQUAL "failed")
    message(FATAL_ERROR "fuzz_b must be failed, is ${status}")
  endif()
  if(name STREQUAL "Fixture.FailingProperty" AND NOT status STREQUAL "failed")
    message(FATAL_ERROR "Fixture.FailingProperty must be failed, is ${status}")
  endif()
  if(name STREQUAL "test_a.nightly" AND NOT (status STREQUAL "passed" AND seconds STREQUAL "1.5"))
    message(FATAL_ERROR "test_a.nightly: ${status} ${seconds}")
  endif()
endforeach()
CMAKE
  cmake -DFILE="$1" -DPASSED="$2" -DFAILED="$3" -DTESTS="$4" -P "$work/check.cmake"
  # CMake's parser accepts a trailing comma; strict JSON does not.
  if grep -B1 '^  \]' "$1" | head -1 | grep -q ',[[:space:]]*$'; then
    echo "verdict $1: a trailing comma before the closing bracket" >&2
    exit 1
  fi
}
# 1. One failing CTest test: not passed.
"$verdict" "$work/j" "$work/g" 42 1500 > "$work/v1.json"
check "$work/v1.json" OFF 1 $((2 + real_cases))
# 2. Plus a failing property in a GoogleTest XML (one self-closing passing case).
cat > "$work/g/fixture.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<testsuites tests="2" failures="1">
  <testsuite name="Fixture" tests="2" failures="1">
    <testcase name="PassingProperty" status="run" result="completed" time="0.5" classname="Fixture" />
    <testcase name="FailingProperty" status="run" result="completed" time="2" classname="Fixture">
      <failure message="Falsifiable after 3 tests" type=""><![CDATA[counterexample "quoted" \ here]]></failure>
    </testcase>
  </testsuite>
</testsuites>
XML
"$verdict" "$work/j" "$work/g" 42 1500 > "$work/v2.json"
check "$work/v2.json" OFF 2 $((4 + real_cases))
# 3. Everything passing: passed.
rm "$work/g/fixture.xml"
sed -i 's/status="fail"/status="run"/; /<failure/d' "$work/j/junit.xml"
"$verdict" "$work/j" "$work/g" 42 1500 > "$work/v3.json"
check "$work/v3.json" ON 0 $((2 + real_cases))
echo "verdict_test: 3 verdicts checked ($real_cases real GoogleTest cases)"
