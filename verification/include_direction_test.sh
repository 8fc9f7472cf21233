#!/usr/bin/env bash
# The include-direction checker (cmake/check_include_direction.cmake) against planted includes.
# Each case builds a scratch lib/ tree and runs the checker on it with the project's own table
# (docs/ARCHITECTURE.md); a planted include against the direction must be refused, naming the
# file, and the clean tree and the project's own lib/ must pass.
#   include_direction_test.sh CMAKE SOURCE_DIR WORK_DIR
set -euo pipefail
cmake_bin=$1 source=$2 work=$3
checker="$source/cmake/check_include_direction.cmake"
table="$source/docs/ARCHITECTURE.md"
failures=0 passed=0

fresh_tree() {
  rm -rf "$work/lib"
  mkdir -p "$work/lib/include/tubempc/gait" "$work/lib/include/tubempc/report" \
           "$work/lib/include/tubempc/io" "$work/lib/src/gait" "$work/lib/src/report"
  printf '#pragma once\n' > "$work/lib/include/tubempc/gait/plan.hpp"
  printf '#pragma once\n#include "tubempc/gait/plan.hpp"\n' > "$work/lib/include/tubempc/report/table.hpp"
  printf '#pragma once\n' > "$work/lib/include/tubempc/io/files.hpp"
  printf '#pragma once\n' > "$work/lib/include/tubempc/io/plan_file.hpp"
  printf '#pragma once\n' > "$work/lib/src/report/private_parts.hpp"
  # allowed: own module, io_core from gait, a lower module from report, a same-folder header
  printf '#include "tubempc/gait/plan.hpp"\n#include "tubempc/io/files.hpp"\n#include <vector>\n' \
    > "$work/lib/src/gait/plan.cpp"
  printf '#include <tubempc/report/table.hpp>\n#include "private_parts.hpp"\n#include "../../include/tubempc/gait/plan.hpp"\n' \
    > "$work/lib/src/report/table.cpp"
}

check() {  # check NAME EXPECT(pass|refuse) [PATTERN] [TABLE]
  local name=$1 expect=$2 pattern=${3:-} tab=${4:-$table} out rc=0
  out=$("$cmake_bin" -DROOT="$work/lib" -DTABLE="$tab" -P "$checker" 2>&1) || rc=$?
  if [ "$expect" = pass ] && [ $rc -eq 0 ]; then
    passed=$((passed + 1)); echo "ok: $name"
  elif [ "$expect" = refuse ] && [ $rc -ne 0 ] && grep -qF -- "$pattern" <<<"$out"; then
    passed=$((passed + 1)); echo "ok: $name (refused: $(grep -F -- "$pattern" <<<"$out" | head -1 | sed 's/^ *//'))"
  else
    failures=$((failures + 1)); echo "FAILED: $name (expected $expect${pattern:+ naming '$pattern'}, exit $rc)"; echo "$out"
  fi
}

mkdir -p "$work"
fresh_tree; check "clean scratch tree" pass

fresh_tree
printf '#include "tubempc/report/table.hpp"\n' > "$work/lib/src/gait/section9.cpp"
check "a file whose name has a digit" refuse "lib/src/gait/section9.cpp"

fresh_tree
mkdir -p "$work/lib/src/gait/deep/er"
printf '#include "tubempc/report/table.hpp"\n' > "$work/lib/src/gait/deep/er/nested.cpp"
check "a file in a nested folder" refuse "lib/src/gait/deep/er/nested.cpp"

fresh_tree
printf '#include <tubempc/report/table.hpp>\n' > "$work/lib/src/gait/angle.cpp"
check "an angle-bracket include of a project header" refuse "lib/src/gait/angle.cpp"

fresh_tree
printf '#include "../../include/tubempc/report/table.hpp"\n' > "$work/lib/src/gait/relative.cpp"
check "a relative ../../include/tubempc path" refuse "lib/src/gait/relative.cpp"

fresh_tree
printf '#include "../report/private_parts.hpp"\n' > "$work/lib/src/gait/private.cpp"
check "a relative include of another module's private header" refuse "lib/src/gait/private.cpp"

fresh_tree
printf '#include "tubempc/io/plan_file.hpp"\n' > "$work/lib/include/tubempc/gait/io_user.hpp"
check "io (not io_core) from gait" refuse "lib/include/tubempc/gait/io_user.hpp"

fresh_tree
printf '#include "tubempc/gait/plan.hpp"\n' > "$work/lib/include/tubempc/gait/g2.def"
mkdir -p "$work/lib/src/unlisted"
printf '#include "tubempc/gait/plan.hpp"\n' > "$work/lib/src/unlisted/x.cpp"
check "a module missing from the table" refuse "module 'unlisted' is not in the table"

# The table is the docs' own: the same planted include passes once the docs' row allows it.
fresh_tree
printf '#include "tubempc/report/table.hpp"\n' > "$work/lib/src/gait/section9.cpp"
sed 's/^| `gait` | \(.*\) |$/| `gait` | \1, report |/' "$table" > "$work/ARCHITECTURE.md"
check "the docs' row edited to allow it" pass "" "$work/ARCHITECTURE.md"

# The third-party table (docs/ARCHITECTURE.md): CGAL, Ceres and MuJoCo only in their module's
# private sources.
fresh_tree
mkdir -p "$work/lib/src/exact" "$work/lib/src/robot" "$work/lib/include/tubempc/robot"
printf '#include <CGAL/Gmpq.h>\n#include <gmpxx.h>\n' > "$work/lib/src/exact/rational.cpp"
printf '#include <mujoco/mujoco.h>\n' > "$work/lib/src/robot/humanoid.cpp"
check "CGAL in exact's sources, MuJoCo in robot's" pass
printf '#include <CGAL/Gmpq.h>\n' > "$work/lib/src/gait/exact_gait.cpp"
check "CGAL outside exact" refuse "lib/src/gait/exact_gait.cpp: #include <CGAL/Gmpq.h> - <CGAL/...> stays in lib/src/exact/"
fresh_tree
mkdir -p "$work/lib/include/tubempc/robot"
printf '#pragma once\n#include <mujoco/mujoco.h>\n' > "$work/lib/include/tubempc/robot/model.hpp"
check "MuJoCo in robot's public header" refuse "lib/include/tubempc/robot/model.hpp: #include <mujoco/mujoco.h> - <mujoco/...> stays in lib/src/robot/"
fresh_tree
printf '#include <ceres/ceres.h>\n' > "$work/lib/src/report/fit_report.cpp"
check "Ceres outside fit" refuse "<ceres/...> stays in lib/src/fit/"
printf '#include <ceres/ceres.h>\n' > "$work/lib/src/report/fit_report.cpp"
sed 's/^| `ceres\/` | fit |$/| `ceres\/` | report |/' "$table" > "$work/ARCHITECTURE.md"
check "the docs' third-party row edited to allow it" pass "" "$work/ARCHITECTURE.md"

rm -rf "$work/lib"
mkdir -p "$work"
cp -r "$source/lib" "$work/lib"
check "the project's own lib/" pass
rm -rf "$work/lib"

echo "$passed passed, $failures failed"
[ $failures -eq 0 ]
