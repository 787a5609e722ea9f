cmake_minimum_required(VERSION 3.25)
project(Viaduct VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the engine is only useful fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VIADUCT_BUILD_TESTS "Build the Catch2 test suite" ON)
option(VIADUCT_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Scale-out (docs/cluster.md): `mpirun -np N viaduct run`. Off by default, so a build without MPI installed works.
option(VIADUCT_WITH_MPI "Build viaduct run for MPI (OpenMPI from Debian: libopenmpi-dev, openmpi-bin)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)

# Unity build by default: each library's files compiled in batches of 8 (CMake's UNITY_BUILD), which about
# halves a clean build on 2 cores (CI builds twice from scratch); the library test programs and tests/mpi keep
# one file per unit (tests/CMakeLists.txt: their files share helper names). File-local helpers must
# therefore have names unique within their library.
# -DCMAKE_UNITY_BUILD=OFF for file-by-file builds while editing one file of a large batch.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()

# Reliability builds (docs/reliability.md), each in its own build folder:
#   VIADUCT_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer everywhere, halting on the first report.
#   VIADUCT_FUZZ: clang's libFuzzer instrumentation and the fuzz targets in tests/fuzz.
option(VIADUCT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VIADUCT_FUZZ "Build the libFuzzer targets (tests/fuzz; needs clang)" OFF)
if(VIADUCT_SANITIZE)
  # -O1: the sanitizers' usual level, and a shorter build for the CI stage than Release's -O3.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VIADUCT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VIADUCT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Instruction set: x86-64-v2 (SSE4.2, POPCNT; every x86-64 server of the last decade) by default, so a
# binary built here runs on any cluster node; VIADUCT_ARCH=native for the build machine's own (AVX2/FMA
# where present: faster, and results may differ from a v2 build in the last bits, since FMA rounds once).
# bench/RESULTS.md compares the two. Empty: the compiler's default.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(VIADUCT_ARCH "x86-64-v2" CACHE STRING "-march value for x86-64 builds (x86-64-v2, x86-64-v3, native or empty)")
else()
  set(VIADUCT_ARCH "" CACHE STRING "-march value (empty: the compiler's default)")
endif()
if(VIADUCT_ARCH)
  add_compile_options(-march=${VIADUCT_ARCH})
endif()

# ---- Dependencies: Debian packages only (see ../shared/reference/build-notes.md) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Spectra REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
if(VIADUCT_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# The Python module `viaduct` (python/, docs/python.md): built when pybind11 (pybind11-dev) is found, for
# /usr/bin/python3 (Debian's, which has numpy and pandas; another python3 may come first on PATH). A module
# is a shared object, so the static libraries it links are then compiled position-independent. Not in the
# sanitizer and fuzzing builds: an instrumented module cannot load into an uninstrumented Python.
option(VIADUCT_BUILD_PYTHON "Build the Python module viaduct when pybind11 is found" ON)
if(VIADUCT_BUILD_PYTHON AND NOT VIADUCT_SANITIZE AND NOT VIADUCT_FUZZ)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
endif()

# SuiteSparse 5.12 on Debian 12 ships neither a CMake config nor a .pc file.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
set(VIADUCT_SUITESPARSE_LIBS)
foreach(lib cholmod umfpack klu amd colamd btf suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND VIADUCT_SUITESPARSE_LIBS ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
add_library(viaduct_suitesparse INTERFACE)
target_include_directories(viaduct_suitesparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(viaduct_suitesparse INTERFACE ${VIADUCT_SUITESPARSE_LIBS})

# ---- Libraries, linked one way: input <- engine <- eurocode <- campaigns <- reports; psd stands alone ----
include(GNUInstallDirs)  # the libraries' install-tree include folder (cmake/ViaductInstall.cmake)
add_subdirectory(input)
add_subdirectory(engine)
add_subdirectory(model_file)
add_subdirectory(psd)
add_subdirectory(eurocode)
add_subdirectory(campaigns)
add_subdirectory(reports)
add_subdirectory(verification)
add_subdirectory(apps)
include(cmake/ViaductInstall.cmake)  # cmake --install, find_package(Viaduct), viaduct:: names

if(VIADUCT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VIADUCT_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(examples)
if(VIADUCT_BUILD_PYTHON AND pybind11_FOUND)
  add_subdirectory(python)
endif()
if(VIADUCT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
