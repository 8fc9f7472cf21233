# tubempc::core   - model, lqr, sets, qp, gait, mpc, sim, atomic CSV/JSON output (Eigen only)
# tubempc::exact  - rational certificates, vertex enumeration, exact QP oracle (CGAL + GMP)
# tubempc::io     - YAML scenarios and the QP exchange format (yaml-cpp)
include(GNUInstallDirs)

# The build refuses an include against the module direction (docs/ARCHITECTURE.md): this target
# scans lib/ at every build, and every library target depends on it.
add_custom_target(include_direction ALL
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DTABLE=${PROJECT_SOURCE_DIR}/docs/ARCHITECTURE.md -P ${PROJECT_SOURCE_DIR}/cmake/check_include_direction.cmake
  COMMENT "Checking the include direction of lib/ (cmake/check_include_direction.cmake)"
  VERBATIM)

set(TUBEMPC_CORE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/common/checks.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/common/number_text.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/common/resources.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/process.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/lti_system.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/lqr/dare.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sets/linear_program.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sets/sets.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sets/reachable_sets.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/qp/qp_problem.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/qp/dense_qp_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/qp/proximal_qp_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/qp/random_qp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/qp/stage_qp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/qp/tridiagonal_qp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/footstep_plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/plane_plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/push_timing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/support_polygon.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/lip_reference.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/sampled_plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/lqr_tube_gait.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/gait_loop.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/lip_walking_plant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/lip_residual.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/omega_bound.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/is_mpc_gait.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/balance.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/gait/compensated_axis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/observer/disturbance_observer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fit/gait_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mpc/is_mpc.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mpc/restricted_mpc.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/text_limits.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/closed_loop.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbance_source.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbance_registry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbances/zero.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbances/constant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbances/flip.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbances/random.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbances/adversarial.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbances/pulse.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/disturbances/square.cpp
  CACHE INTERNAL "core sources (also rebuilt with EIGEN_RUNTIME_NO_MALLOC by the allocation test)")
add_library(tubempc_core ${TUBEMPC_CORE_SOURCES})
add_library(tubempc::core ALIAS tubempc_core)
set_target_properties(tubempc_core PROPERTIES EXPORT_NAME core OUTPUT_NAME tubempc_core
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(tubempc_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tubempc_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:tubempc_warnings>)
target_compile_features(tubempc_core PUBLIC cxx_std_20)

add_library(tubempc_exact
  src/exact/rational.cpp
  src/exact/certificates.cpp
  src/exact/vertex_enumeration.cpp
  src/exact/qp_oracle.cpp
)
add_library(tubempc::exact ALIAS tubempc_exact)
set_target_properties(tubempc_exact PROPERTIES EXPORT_NAME exact OUTPUT_NAME tubempc_exact
  POSITION_INDEPENDENT_CODE ON)
target_link_libraries(tubempc_exact PUBLIC tubempc_core PRIVATE CGAL::CGAL $<BUILD_INTERFACE:tubempc_warnings>)

add_library(tubempc_io
  src/io/qp_json.cpp
  src/io/report_builder.cpp
  src/io/scenario.cpp
  src/io/plan.cpp
  src/io/gait_scenario.cpp
  src/io/yaml_strict.cpp
)
add_library(tubempc::io ALIAS tubempc_io)
set_target_properties(tubempc_io PROPERTIES EXPORT_NAME io OUTPUT_NAME tubempc_io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(tubempc_io PUBLIC tubempc_core PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:tubempc_warnings>)

# tubempc::formulations - the gait controller formulations, one file each, and their registry
# (the restricted IS-MPC's exact check links tubempc::exact).
add_library(tubempc_formulations
  src/formulations/registry.cpp
  src/formulations/nominal_mpc.cpp
  src/formulations/lqr_tube.cpp
  src/formulations/nominal_is_mpc.cpp
  src/formulations/restricted_is_mpc.cpp
  src/formulations/shrinking_box_is_mpc.cpp
  src/formulations/tracking_is_mpc.cpp
  src/formulations/restricted_tracking_is_mpc.cpp
  src/formulations/is_mpc_certificate.cpp
  src/formulations/compensated_parts.cpp
  src/formulations/compensated_mpc.cpp
  src/formulations/compensated_lqr_tube.cpp
  src/formulations/compensated_is_mpc.cpp
  src/formulations/compensated_restricted_is_mpc.cpp
)
add_library(tubempc::formulations ALIAS tubempc_formulations)
set_target_properties(tubempc_formulations PROPERTIES EXPORT_NAME formulations OUTPUT_NAME tubempc_formulations
  POSITION_INDEPENDENT_CODE ON)
target_link_libraries(tubempc_formulations PUBLIC tubempc_core PRIVATE tubempc_exact $<BUILD_INTERFACE:tubempc_warnings>)

# tubempc::robot: the multibody humanoid plant in MuJoCo (the only target that sees MuJoCo);
# built when Debian's libmujoco-dev is installed (.ci/setup installs it).
# Debian 12's mujocoConfig.cmake names /usr/include/libqhull_r/ (a package of its own) as an
# include directory of mujoco::mujoco; the header and the library are found directly instead.
find_path(TUBEMPC_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(TUBEMPC_MUJOCO_LIBRARY mujoco)
if(TUBEMPC_MUJOCO_INCLUDE_DIR AND TUBEMPC_MUJOCO_LIBRARY)
  add_library(tubempc_robot src/robot/humanoid.cpp src/robot/humanoid_gait.cpp src/robot/model_fingerprint.cpp src/robot/robot_description.cpp
    src/robot/robot_filmstrip.cpp)
  add_library(tubempc::robot ALIAS tubempc_robot)
  set_target_properties(tubempc_robot PROPERTIES EXPORT_NAME robot OUTPUT_NAME tubempc_robot POSITION_INDEPENDENT_CODE ON)
  target_include_directories(tubempc_robot PRIVATE ${TUBEMPC_MUJOCO_INCLUDE_DIR})
  target_link_libraries(tubempc_robot PUBLIC tubempc_core PRIVATE tubempc_io yaml-cpp ${TUBEMPC_MUJOCO_LIBRARY} $<BUILD_INTERFACE:tubempc_warnings>)
else()
  message(STATUS "MuJoCo not found (Debian: libmujoco-dev): tubempc::robot and the robot tests are skipped")
endif()

# tubempc::experiment - scenario -> experiment (formulation, plant, disturbance), the pushes.
add_library(tubempc_experiment
  src/plant/plant_kind.cpp
  src/plant/lip_plant.cpp
  src/plant/measured_log.cpp
  src/experiment/gait_experiment.cpp
  src/experiment/push.cpp
  src/experiment/synthetic_log.cpp
  src/experiment/log_deviation.cpp
  src/experiment/amplitude_search.cpp
  src/experiment/plant_identity.cpp
  src/experiment/restriction_binding.cpp
)
add_library(tubempc::experiment ALIAS tubempc_experiment)
set_target_properties(tubempc_experiment PROPERTIES EXPORT_NAME experiment OUTPUT_NAME tubempc_experiment
  POSITION_INDEPENDENT_CODE ON)
target_link_libraries(tubempc_experiment PUBLIC tubempc_io tubempc_formulations PRIVATE $<BUILD_INTERFACE:tubempc_warnings>)
if(TARGET tubempc_robot)
  target_sources(tubempc_experiment PRIVATE src/plant/robot_plant.cpp)
  target_link_libraries(tubempc_experiment PUBLIC tubempc_robot)
  target_compile_definitions(tubempc_experiment PRIVATE TUBEMPC_HAVE_ROBOT=1)
endif()

# The embedded default scenarios (the README's main job needs no file).
file(READ ${PROJECT_SOURCE_DIR}/datasets/scenarios/section2_3.yaml SECTION23_YAML)
file(READ ${PROJECT_SOURCE_DIR}/datasets/scenarios/section3_lqr_tube.yaml SECTION3_YAML)
file(READ ${PROJECT_SOURCE_DIR}/datasets/scenarios/section3_omega.yaml SECTION3_OMEGA_YAML)
file(READ ${PROJECT_SOURCE_DIR}/datasets/scenarios/section4_is_mpc.yaml SECTION4_YAML)
configure_file(${PROJECT_SOURCE_DIR}/cmake/embed.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/tubempc/embedded_scenarios.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/datasets/scenarios/section2_3.yaml
             ${PROJECT_SOURCE_DIR}/datasets/scenarios/section3_lqr_tube.yaml ${PROJECT_SOURCE_DIR}/datasets/scenarios/section3_omega.yaml
             ${PROJECT_SOURCE_DIR}/datasets/scenarios/section4_is_mpc.yaml)

find_package(Threads REQUIRED)
add_library(tubempc_report src/report/reproduce.cpp src/report/reproduce_common.cpp
  src/report/mann_whitney.cpp src/report/bench_compare.cpp
  src/report/history_record.cpp src/report/history_store.cpp src/report/history_page.cpp
  src/report/section2.cpp src/report/section3.cpp src/report/section4.cpp src/report/section_formulations.cpp
  src/report/section_departures.cpp src/report/gait_sets.cpp
  src/report/lti_sets.cpp src/report/walk_qps.cpp src/report/margins.cpp src/report/claim_map.cpp src/report/robot_pushes.cpp src/report/compare.cpp src/report/feasibility.cpp src/report/sweep.cpp
  src/report/parallel.cpp)
add_library(tubempc::report ALIAS tubempc_report)
set_target_properties(tubempc_report PROPERTIES EXPORT_NAME report OUTPUT_NAME tubempc_report POSITION_INDEPENDENT_CODE ON)
target_include_directories(tubempc_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(tubempc_report PRIVATE TUBEMPC_VERSION="${PROJECT_VERSION}")
target_link_libraries(tubempc_report PUBLIC tubempc_experiment tubempc_io tubempc_exact Threads::Threads
                      PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:tubempc_warnings>)

# tubempc::fit: identification with Ceres (the only target that sees Ceres).
find_package(Ceres 2.1 REQUIRED)
add_library(tubempc_fit src/fit/lip_fit.cpp)
add_library(tubempc::fit ALIAS tubempc_fit)
set_target_properties(tubempc_fit PROPERTIES EXPORT_NAME fit OUTPUT_NAME tubempc_fit POSITION_INDEPENDENT_CODE ON)
target_link_libraries(tubempc_fit PUBLIC tubempc_core PRIVATE Ceres::ceres $<BUILD_INTERFACE:tubempc_warnings>)

# tubempc::robot_studies: the tubes on the multibody humanoid (push margins, CoM-height
# mismatch, log -> fit -> tube, `tubempc robot-report`); needs the reports and the fit.
add_library(tubempc_robot_studies src/report/robot_studies.cpp src/report/robot_report.cpp src/report/gait_run_artifacts.cpp)
add_library(tubempc::robot_studies ALIAS tubempc_robot_studies)
set_target_properties(tubempc_robot_studies PROPERTIES EXPORT_NAME robot_studies OUTPUT_NAME tubempc_robot_studies POSITION_INDEPENDENT_CODE ON)
target_link_libraries(tubempc_robot_studies PUBLIC tubempc_report tubempc_fit
                      PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:tubempc_warnings>)

if(TUBEMPC_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  # The argument parser alone (also driven by the command-line fuzz target).
  add_library(tubempc_cli_parse STATIC src/cli/command_line.cpp)
  target_include_directories(tubempc_cli_parse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/cli)
  target_link_libraries(tubempc_cli_parse PUBLIC CLI11::CLI11 tubempc_core PRIVATE tubempc_warnings)
  add_executable(tubempc src/cli/main.cpp src/cli/gait_and_lti_commands.cpp src/cli/report_commands.cpp src/cli/fit_commands.cpp
    src/cli/history_commands.cpp)
  target_link_libraries(tubempc PRIVATE tubempc_cli_parse tubempc_robot_studies tubempc_report tubempc_fit tubempc_io tubempc_exact tubempc_warnings)
  set_target_properties(tubempc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS tubempc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(TUBEMPC_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()

include(CMakePackageConfigHelpers)
set(TUBEMPC_LIBRARIES tubempc_core tubempc_exact tubempc_formulations tubempc_experiment tubempc_io tubempc_report tubempc_fit tubempc_robot_studies)
if(TARGET tubempc_robot)
  list(APPEND TUBEMPC_LIBRARIES tubempc_robot)
endif()
foreach(t ${TUBEMPC_LIBRARIES})
  add_dependencies(${t} include_direction)
endforeach()

install(TARGETS ${TUBEMPC_LIBRARIES} EXPORT tubempcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tubempc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tubempcTargets NAMESPACE tubempc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tubempc)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tubempcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tubempcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tubempc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tubempcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tubempcConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tubempcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tubempc)
