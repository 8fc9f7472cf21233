find_package(benchmark REQUIRED)

function(tubempc_benchmark name)
  cmake_parse_arguments(B "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE benchmark::benchmark tubempc_warnings ${B_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/verification/support ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE TUBEMPC_BUILD_DESCRIPTION="${TUBEMPC_BUILD_DESCRIPTION}")
endfunction()

add_library(tubempc_bench_support STATIC ${PROJECT_SOURCE_DIR}/verification/support/random_systems.cpp)
target_include_directories(tubempc_bench_support PUBLIC ${PROJECT_SOURCE_DIR}/verification/support)
target_link_libraries(tubempc_bench_support PUBLIC tubempc::core)

tubempc_benchmark(bench_sets LIBS tubempc::exact tubempc_bench_support)
tubempc_benchmark(bench_qp LIBS tubempc::core)
tubempc_benchmark(bench_margins LIBS tubempc::report)
tubempc_benchmark(bench_fit LIBS tubempc::fit tubempc::experiment)
if(TARGET tubempc_robot)
  tubempc_benchmark(bench_robot LIBS tubempc::experiment)
  target_compile_definitions(bench_robot PRIVATE TUBEMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The benchmark JSON says which build it measured (TUBEMPC_NATIVE); a CTest of the ci label.
if(TUBEMPC_BUILD_TESTS)
  add_test(NAME benchmark_build_context COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_context_test.sh $<TARGET_FILE:bench_qp>
           ${PROJECT_BINARY_DIR}/CMakeCache.txt ${CMAKE_CURRENT_BINARY_DIR}/build_context_work)
  set_tests_properties(benchmark_build_context PROPERTIES LABELS "ci;unit")
endif()
