find_package(benchmark REQUIRED)

function(tubempc_benchmark name)
  cmake_parse_arguments(B "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE benchmark::benchmark tubempc_warnings ${B_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/verification/support)
endfunction()

add_library(tubempc_bench_support STATIC ${PROJECT_SOURCE_DIR}/verification/support/random_systems.cpp)
target_include_directories(tubempc_bench_support PUBLIC ${PROJECT_SOURCE_DIR}/verification/support)
target_link_libraries(tubempc_bench_support PUBLIC tubempc::core)

tubempc_benchmark(bench_sets LIBS tubempc::exact tubempc_bench_support)
tubempc_benchmark(bench_qp LIBS tubempc::core)
tubempc_benchmark(bench_margins LIBS tubempc::report)
tubempc_benchmark(bench_fit LIBS tubempc::fit tubempc::experiment)
