find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)

add_library(tubempc_test_support STATIC
  support/random_systems.cpp
  support/invariants.cpp
  support/random_semidefinite_qp.cpp)
target_include_directories(tubempc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(tubempc_test_support PUBLIC tubempc::core GTest::gtest tubempc_warnings)

# Property tests run with a fixed seed and a modest sample count in CI, and with many more
# samples and the night's seed under the `nightly` label (ctest -L nightly, see nightly.sh).
set(TUBEMPC_RC_CI "seed=20261213 max_success=60 verbose_progress=0")

# Labels: ci (what CI runs) plus unit, property (the program has rapidcheck properties) or
# reproduction (KIND reproduction: the paper's claims on plans and scenarios); nightly for the
# large-sample runs (ctest -L unit, -L property, -L reproduction, -L nightly).
function(tubempc_test name)
  cmake_parse_arguments(T "" "KIND" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tubempc_test_support rapidcheck_gtest rapidcheck GTest::gtest_main ${T_LIBS})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_KIND)
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp src)
    string(FIND "${src}" "RC_GTEST_PROP" has_property)
    if(has_property GREATER -1)
      set(T_KIND property)
    else()
      set(T_KIND unit)
    endif()
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "ci;${T_KIND}" ENVIRONMENT "RC_PARAMS=${TUBEMPC_RC_CI}")
  # Nightly: many more samples and a seed that changes every night (printed by nightly.sh).
  add_test(NAME ${name}.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/nightly.sh $<TARGET_FILE:${name}>)
  set_tests_properties(${name}.nightly PROPERTIES LABELS "nightly")
endfunction()

tubempc_test(test_model)
tubempc_test(test_number_text)
tubempc_test(test_lqr)
tubempc_test(test_sets LIBS tubempc::exact)
tubempc_test(test_reachable_sets LIBS tubempc::exact)
tubempc_test(test_exact LIBS tubempc::exact)

# find_package(tubempc) from an install, in a separate downstream project.
add_test(NAME package_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer ${CMAKE_CURRENT_BINARY_DIR}/package_consumer_work "${CMAKE_CXX_FLAGS}")
set_tests_properties(package_consumer PROPERTIES LABELS "ci;unit" TIMEOUT 600)

tubempc_test(test_qp LIBS tubempc::exact)
tubempc_test(test_qp_claims LIBS tubempc::exact)
tubempc_test(test_qp_semidefinite LIBS tubempc::exact)

# The core sources rebuilt with EIGEN_RUNTIME_NO_MALLOC (and assertions on) for the allocation
# tests of the QP solvers and the closed-loop MPC steps.
add_library(tubempc_core_nomalloc STATIC ${TUBEMPC_CORE_SOURCES})
target_include_directories(tubempc_core_nomalloc PUBLIC ${PROJECT_SOURCE_DIR}/lib/include)
target_compile_definitions(tubempc_core_nomalloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(tubempc_core_nomalloc PUBLIC -UNDEBUG)
target_link_libraries(tubempc_core_nomalloc PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
add_executable(test_qp_no_malloc test_qp_no_malloc.cpp)
target_link_libraries(test_qp_no_malloc PRIVATE tubempc_core_nomalloc GTest::gtest_main tubempc_warnings)
add_test(NAME test_qp_no_malloc COMMAND test_qp_no_malloc)
set_tests_properties(test_qp_no_malloc PROPERTIES LABELS "ci;unit")
tubempc_test(test_qp_is_mpc LIBS tubempc::exact)
tubempc_test(test_qp_stage LIBS tubempc::exact)
tubempc_test(test_mpc LIBS tubempc::io)
target_compile_definitions(test_mpc PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tubempc_test(test_recursive_feasibility)
tubempc_test(test_mpc_properties LIBS tubempc::exact)
tubempc_test(test_io LIBS tubempc::experiment)
target_compile_definitions(test_io PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tubempc_test(test_gait_plans LIBS tubempc::io)
tubempc_test(test_gait_tube KIND reproduction LIBS tubempc::io tubempc::exact)
tubempc_test(test_gait_is_mpc LIBS tubempc::formulations tubempc::exact)
tubempc_test(test_margins KIND reproduction LIBS tubempc::report)
target_compile_definitions(test_margins PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tubempc_test(test_claim_map KIND reproduction LIBS tubempc::report)
target_compile_definitions(test_claim_map PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tubempc_test(test_feasibility KIND reproduction LIBS tubempc::report)
tubempc_test(test_formulations KIND reproduction LIBS tubempc::report)
target_compile_definitions(test_formulations PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_formulations PRIVATE yaml-cpp)
if(TARGET tubempc_robot)
  tubempc_test(test_robot KIND reproduction LIBS tubempc::robot tubempc::experiment tubempc::report)
  target_compile_definitions(test_robot PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tubempc_test(test_robot_fall KIND reproduction LIBS tubempc::robot tubempc::experiment)
  target_compile_definitions(test_robot_fall PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tubempc_test(test_robot_stabiliser KIND reproduction LIBS tubempc::robot tubempc::experiment)
  target_compile_definitions(test_robot_stabiliser PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tubempc_test(test_robot_landing KIND reproduction LIBS tubempc::robot tubempc::experiment)
  target_compile_definitions(test_robot_landing PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tubempc_test(test_robot_compensation KIND reproduction LIBS tubempc::robot tubempc::experiment)
  target_compile_definitions(test_robot_compensation PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tubempc_test(test_robot_section4_tube KIND reproduction LIBS tubempc::robot tubempc::experiment tubempc::robot_studies)
  target_compile_definitions(test_robot_section4_tube PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tubempc_test(test_robot_g1 KIND reproduction LIBS tubempc::robot tubempc::experiment tubempc::robot_studies)
  target_compile_definitions(test_robot_g1 PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tubempc_test(test_robot_pushes KIND reproduction LIBS tubempc::robot_studies)
  target_compile_definitions(test_robot_pushes PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "test_robot skipped: MuJoCo (libmujoco-dev) not found")
endif()
target_include_directories(test_formulations PRIVATE ${PROJECT_BINARY_DIR}/lib/generated)
tubempc_test(test_fit KIND reproduction LIBS tubempc::fit tubempc::experiment)
tubempc_test(test_bench_compare LIBS tubempc::report)
tubempc_test(test_history LIBS tubempc::report)
tubempc_test(test_observer KIND reproduction LIBS tubempc::experiment)
target_compile_definitions(test_observer PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tubempc_test(test_observer_decay KIND reproduction LIBS tubempc::experiment)
target_compile_definitions(test_observer_decay PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tubempc_test(test_restriction_binding KIND reproduction LIBS tubempc::experiment)
target_compile_definitions(test_restriction_binding PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Nightly only: the exact oracle on every QP of a full gait of every formulation (minutes).
add_executable(test_gait_oracle test_gait_oracle.cpp)
target_link_libraries(test_gait_oracle PRIVATE tubempc::experiment tubempc::exact GTest::gtest_main)
add_test(NAME test_gait_oracle.nightly COMMAND test_gait_oracle)
set_tests_properties(test_gait_oracle.nightly PROPERTIES LABELS "nightly" TIMEOUT 3600)
target_compile_definitions(test_gait_tube PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(test_gait_plans PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TUBEMPC_BUILD_CLI)
  add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tubempc> ${PROJECT_SOURCE_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
  set_tests_properties(cli PROPERTIES LABELS "ci;reproduction")
  add_test(NAME paper_regression COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh $<TARGET_FILE:tubempc> ${PROJECT_SOURCE_DIR})
  set_tests_properties(paper_regression PROPERTIES LABELS "ci;reproduction")
  # The committed LIP compare reports regenerated and every number compared (seconds each).
  foreach(report standard_plans hrp4_plans section4_eq18)
    add_test(NAME compare_${report}_regression COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh $<TARGET_FILE:tubempc>
             ${PROJECT_SOURCE_DIR} compare_${report})
    set_tests_properties(compare_${report}_regression PROPERTIES LABELS "ci;reproduction")
  endforeach()
  # A sweep sharded by GNU parallel (ci) and by a single-node Slurm started by the test (nightly),
  # merged and compared byte for byte with the unsharded run; exit 77: skipped, with the reason.
  add_test(NAME sweep_scheduler_parallel COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_scheduler_test.sh parallel $<TARGET_FILE:tubempc>
           ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_parallel_work)
  set_tests_properties(sweep_scheduler_parallel PROPERTIES LABELS "ci;reproduction" SKIP_RETURN_CODE 77 TIMEOUT 600)
  add_test(NAME sweep_scheduler_slurm.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_scheduler_test.sh slurm $<TARGET_FILE:tubempc>
           ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_slurm_work)
  set_tests_properties(sweep_scheduler_slurm.nightly PROPERTIES LABELS "nightly" SKIP_RETURN_CODE 77 TIMEOUT 1200)
  if(TARGET tubempc_robot)
    # reports/robot regenerated: the default robot loop, the stabiliser and the MPC on the 0.1 s
    # estimate (about 22 minutes on 2 cores: nightly).
    add_test(NAME robot_regression.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh $<TARGET_FILE:tubempc> ${PROJECT_SOURCE_DIR} robot)
    set_tests_properties(robot_regression.nightly PROPERTIES LABELS "nightly" TIMEOUT 3600)
    # reports/robot_open_loop: the same on the loop before issue 32 (kappa = 0.005, no stabiliser;
    # about 19 minutes on 2 cores: nightly).
    add_test(NAME robot_open_loop_regression.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh $<TARGET_FILE:tubempc>
             ${PROJECT_SOURCE_DIR} robot_open_loop)
    set_tests_properties(robot_open_loop_regression.nightly PROPERTIES LABELS "nightly" TIMEOUT 3600)
    # reports/robot_g1: the same report on the Unitree G1 (datasets/scenarios/g1_stabilised.yaml, its own plans)
    add_test(NAME robot_g1_regression.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh $<TARGET_FILE:tubempc>
             ${PROJECT_SOURCE_DIR} robot_g1)
    set_tests_properties(robot_g1_regression.nightly PROPERTIES LABELS "nightly" TIMEOUT 3600)
    # reports/robot_section4: the same report on JVRC-1 with the paper's Section 4.2 tube (jvrc1_section4.yaml)
    add_test(NAME robot_section4_regression.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh $<TARGET_FILE:tubempc>
             ${PROJECT_SOURCE_DIR} robot_section4)
    set_tests_properties(robot_section4_regression.nightly PROPERTIES LABELS "nightly" TIMEOUT 3600)
    # reports/compare/jvrc1_hrp4_plans: the 25 HRP-4 plans on JVRC-1's default loop (about 4 minutes)
    add_test(NAME compare_jvrc1_hrp4_plans_regression.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh
             $<TARGET_FILE:tubempc> ${PROJECT_SOURCE_DIR} compare_jvrc1_hrp4_plans)
    set_tests_properties(compare_jvrc1_hrp4_plans_regression.nightly PROPERTIES LABELS "nightly" TIMEOUT 3600)
    # reports/compare/robots: every formulation on both robots in one compare report (about 11 minutes)
    add_test(NAME compare_robots_regression.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh $<TARGET_FILE:tubempc>
             ${PROJECT_SOURCE_DIR} compare_robots)
    set_tests_properties(compare_robots_regression.nightly PROPERTIES LABELS "nightly" TIMEOUT 5400)
    # reports/compare/robots_section4: both robots' loops with the paper's Section 4.2 tube (about 6 minutes)
    add_test(NAME compare_robots_section4_regression.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paper_regression.sh
             $<TARGET_FILE:tubempc> ${PROJECT_SOURCE_DIR} compare_robots_section4)
    set_tests_properties(compare_robots_section4_regression.nightly PROPERTIES LABELS "nightly" TIMEOUT 3600)
  endif()
  add_test(NAME cli_refusal COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_refusal_test.sh $<TARGET_FILE:tubempc> ${PROJECT_SOURCE_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/cli_refusal_work)
  set_tests_properties(cli_refusal PROPERTIES LABELS "ci;reproduction" TIMEOUT 600)
  # The history page in headless Chromium (skipped, exit 77, where Chromium is missing); the
  # screenshot stays in history_browser_work/history_page.png.
  add_test(NAME history_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/history_browser_test.sh $<TARGET_FILE:tubempc> ${PROJECT_SOURCE_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/history_browser_work)
  set_tests_properties(history_browser PROPERTIES LABELS "ci;unit" SKIP_RETURN_CODE 77 TIMEOUT 300)
  # The nightly run of the same checks (a corrupted cell, an edited scenario, a killed worker).
  add_test(NAME cli_refusal.nightly COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_refusal_test.sh $<TARGET_FILE:tubempc> ${PROJECT_SOURCE_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/cli_refusal_nightly_work)
  set_tests_properties(cli_refusal.nightly PROPERTIES LABELS "nightly" TIMEOUT 600)
endif()

# The Python module (pytest, verification/python): the CLI's numbers bit for bit, the exception
# types, the arrays, the GIL, the install and the examples. Skipped with a message when the module
# is not built or the interpreter lacks pytest, numpy or matplotlib.
if(TARGET tubempc_python AND TUBEMPC_BUILD_CLI)
  execute_process(COMMAND ${TUBEMPC_PYTHON_EXECUTABLE} -c "import pytest, numpy, matplotlib"
                  RESULT_VARIABLE tubempc_python_test_deps OUTPUT_QUIET ERROR_QUIET)
  if(tubempc_python_test_deps EQUAL 0)
    add_test(NAME python_module COMMAND ${TUBEMPC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
             --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python_work ${CMAKE_CURRENT_SOURCE_DIR}/python)
    # Under the sanitizer build the uninstrumented interpreter loads an instrumented module: ASan's
    # runtime must come first (LD_PRELOAD), and the interpreter's own allocations are not leaks.
    set(tubempc_python_sanitizer_env "")
    set(tubempc_python_timeout 900)
    if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
      # libstdc++ too: the interpreter does not link it, and ASan's __cxa_throw interceptor finds
      # no real function to call unless the library is there when ASan starts.
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE tubempc_libasan
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6 OUTPUT_VARIABLE tubempc_libstdcxx
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      set(tubempc_python_sanitizer_env ";LD_PRELOAD=${tubempc_libasan} ${tubempc_libstdcxx};ASAN_OPTIONS=detect_leaks=0")
      set(tubempc_python_timeout 5400)
    endif()
    set_tests_properties(python_module PROPERTIES LABELS "ci;reproduction" TIMEOUT ${tubempc_python_timeout}
      ENVIRONMENT "PYTHONPATH=${TUBEMPC_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;TUBEMPC_CLI=$<TARGET_FILE:tubempc>;TUBEMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR};TUBEMPC_BINARY_DIR=${PROJECT_BINARY_DIR};TUBEMPC_PYTHON_INSTALL_DIR=${TUBEMPC_PYTHON_INSTALL_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}${tubempc_python_sanitizer_env}")
  else()
    message(STATUS "${TUBEMPC_PYTHON_EXECUTABLE} lacks pytest, numpy or matplotlib (Debian: python3-pytest python3-numpy "
                   "python3-matplotlib): the Python module's tests are skipped")
  endif()
endif()

# The include-direction checker against a planted include of each kind (a file name with a digit,
# a nested folder, <tubempc/...>, a relative ../../include path, another module's private header).
add_test(NAME include_direction COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_direction_test.sh ${CMAKE_COMMAND}
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/include_direction_work)
set_tests_properties(include_direction PROPERTIES LABELS "ci;unit")

# The nightly verdict (verify.sh's verdict.json) on fixtures and on a real GoogleTest XML.
add_test(NAME verify_verdict COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verdict_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/verdict.sh
         $<TARGET_FILE:test_io> ${CMAKE_CURRENT_BINARY_DIR}/verdict_work)
set_tests_properties(verify_verdict PROPERTIES LABELS "ci;unit")

# libFuzzer targets (clang): built with the project as an external clang build, run for a few
# seconds each in CI and ten minutes each nightly.
find_program(TUBEMPC_CLANGXX clang++)
if(TUBEMPC_CLANGXX)
  include(ExternalProject)
  set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_build)
  ExternalProject_Add(tubempc_fuzzers
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
    BINARY_DIR ${fuzz_bin}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${TUBEMPC_CLANGXX} -DCMAKE_BUILD_TYPE=None
               -DTUBEMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  set(fuzz_seeds_scenario ${PROJECT_SOURCE_DIR}/datasets/scenarios/section2_3.yaml
      ${PROJECT_SOURCE_DIR}/datasets/plans/straight_10.yaml ${PROJECT_SOURCE_DIR}/datasets/scenarios/section4_is_mpc.yaml
      ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/log_small.csv)
  set(fuzz_seeds_qp_json ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/qp_small.json)
  set(fuzz_seeds_cli ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/cli_run ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/cli_qp)
  set(fuzz_seeds_sweep ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/sweep_grid.yaml ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/sweep_cell.csv)
  foreach(target scenario qp_json cli sweep)
    add_test(NAME fuzz_${target}_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzer.sh ${fuzz_bin}/${target}_fuzzer
             ${CMAKE_CURRENT_BINARY_DIR}/fuzz_work_${target} 5 ${fuzz_seeds_${target}})
    set_tests_properties(fuzz_${target}_smoke PROPERTIES LABELS "ci;property" TIMEOUT 120)
    add_test(NAME fuzz_${target} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzer.sh ${fuzz_bin}/${target}_fuzzer
             ${CMAKE_CURRENT_BINARY_DIR}/fuzz_work_${target}_nightly 600 ${fuzz_seeds_${target}})
    set_tests_properties(fuzz_${target} PROPERTIES LABELS "nightly" TIMEOUT 1800)
  endforeach()
endif()
