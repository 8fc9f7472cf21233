# The libFuzzer targets, built with clang (libFuzzer + AddressSanitizer) as an external project
# of the main build, so that the tests only run them. Each target compiles the library sources
# it exercises.
cmake_minimum_required(VERSION 3.22)
project(tubempc_fuzzers LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
set(SRC ${TUBEMPC_SOURCE_DIR}/lib/src)
add_compile_options(-O1 -g -fsanitize=fuzzer-no-link,address)
add_compile_definitions(NDEBUG)
add_library(fuzz_core STATIC
  ${SRC}/common/checks.cpp ${SRC}/common/number_text.cpp ${SRC}/common/resources.cpp ${SRC}/model/lti_system.cpp ${SRC}/lqr/dare.cpp
  ${SRC}/sets/linear_program.cpp ${SRC}/sets/sets.cpp ${SRC}/sets/reachable_sets.cpp ${SRC}/qp/qp_problem.cpp
  ${SRC}/qp/dense_qp_solver.cpp ${SRC}/qp/stage_qp.cpp ${SRC}/mpc/restricted_mpc.cpp ${SRC}/io/files.cpp ${SRC}/io/process.cpp
  ${SRC}/sim/closed_loop.cpp ${SRC}/sim/disturbance_source.cpp ${SRC}/sim/disturbance_registry.cpp ${SRC}/sim/disturbances/zero.cpp
  ${SRC}/sim/disturbances/constant.cpp ${SRC}/sim/disturbances/flip.cpp ${SRC}/sim/disturbances/random.cpp ${SRC}/sim/disturbances/adversarial.cpp
  ${SRC}/sim/disturbances/pulse.cpp ${SRC}/sim/disturbances/square.cpp ${SRC}/io/scenario.cpp ${SRC}/io/qp_json.cpp ${SRC}/io/yaml_strict.cpp
  ${SRC}/io/plan.cpp ${SRC}/io/gait_scenario.cpp ${SRC}/gait/sampled_plan.cpp ${SRC}/gait/lqr_tube_gait.cpp ${SRC}/gait/gait_loop.cpp ${SRC}/gait/lip_walking_plant.cpp ${SRC}/gait/omega_bound.cpp ${SRC}/fit/gait_log.cpp ${SRC}/gait/is_mpc_gait.cpp ${SRC}/mpc/is_mpc.cpp ${SRC}/qp/tridiagonal_qp.cpp ${SRC}/gait/footstep_plan.cpp ${SRC}/gait/plane_plan.cpp ${SRC}/gait/push_timing.cpp ${SRC}/gait/support_polygon.cpp
  ${SRC}/gait/lip_reference.cpp ${SRC}/gait/balance.cpp ${SRC}/io/text_limits.cpp
  ${SRC}/gait/compensated_axis.cpp ${SRC}/observer/disturbance_observer.cpp)
target_include_directories(fuzz_core PUBLIC ${TUBEMPC_SOURCE_DIR}/lib/include)
target_link_libraries(fuzz_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
foreach(name scenario_fuzzer qp_json_fuzzer)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fuzz_core)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address)
endforeach()
add_executable(cli_fuzzer cli_fuzzer.cpp ${SRC}/cli/command_line.cpp)
target_include_directories(cli_fuzzer PRIVATE ${SRC}/cli)
target_link_libraries(cli_fuzzer PRIVATE CLI11::CLI11 fuzz_core)
target_link_options(cli_fuzzer PRIVATE -fsanitize=fuzzer,address)
# The sweep grid parser and the cell-file check (issue 23).
# The sweep runs cells through the formulation registry, whose restricted IS-MPC has an exact
# (CGAL) check: the experiment, formulation and exact sources join it.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
add_executable(sweep_fuzzer sweep_fuzzer.cpp ${SRC}/report/sweep.cpp ${SRC}/report/parallel.cpp ${SRC}/report/robot_pushes.cpp ${SRC}/experiment/amplitude_search.cpp
  ${SRC}/plant/plant_kind.cpp ${SRC}/plant/lip_plant.cpp
  ${SRC}/experiment/gait_experiment.cpp ${SRC}/experiment/push.cpp ${SRC}/experiment/plant_identity.cpp ${SRC}/experiment/restriction_binding.cpp
  ${SRC}/formulations/registry.cpp ${SRC}/formulations/nominal_mpc.cpp ${SRC}/formulations/lqr_tube.cpp
  ${SRC}/formulations/nominal_is_mpc.cpp ${SRC}/formulations/restricted_is_mpc.cpp ${SRC}/formulations/shrinking_box_is_mpc.cpp
  ${SRC}/formulations/tracking_is_mpc.cpp ${SRC}/formulations/restricted_tracking_is_mpc.cpp ${SRC}/formulations/is_mpc_certificate.cpp
  ${SRC}/formulations/compensated_parts.cpp ${SRC}/formulations/compensated_mpc.cpp ${SRC}/formulations/compensated_lqr_tube.cpp
  ${SRC}/formulations/compensated_is_mpc.cpp ${SRC}/formulations/compensated_restricted_is_mpc.cpp
  ${SRC}/exact/rational.cpp ${SRC}/exact/certificates.cpp ${SRC}/exact/vertex_enumeration.cpp ${SRC}/exact/qp_oracle.cpp)
target_compile_definitions(sweep_fuzzer PRIVATE TUBEMPC_VERSION="fuzz" TUBEMPC_SOURCE_DIR="${TUBEMPC_SOURCE_DIR}")
target_link_libraries(sweep_fuzzer PRIVATE fuzz_core CGAL::CGAL)
target_link_options(sweep_fuzzer PRIVATE -fsanitize=fuzzer,address)
