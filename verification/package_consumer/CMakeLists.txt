# A tiny downstream project: proves that an installed tubempc is usable via find_package.
cmake_minimum_required(VERSION 3.22)
project(tubempc_consumer LANGUAGES CXX)
find_package(tubempc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tubempc::core tubempc::exact)
