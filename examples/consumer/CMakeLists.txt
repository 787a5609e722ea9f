# A program outside the project that uses the installed engine (issue 21): configure with
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<the prefix of cmake --install>
# It builds the worked example examples/bridge_to_verdict.cpp against the package, not the source tree.
cmake_minimum_required(VERSION 3.25)
project(ViaductConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(Viaduct 0.1 REQUIRED)
add_executable(bridge_to_verdict ${CMAKE_CURRENT_SOURCE_DIR}/../bridge_to_verdict.cpp)
target_link_libraries(bridge_to_verdict PRIVATE viaduct::eurocode viaduct::engine)
