cmake_minimum_required(VERSION 3.20)
project(plc LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PLC_BUILD_TESTS "Build tests" ON)
option(PLC_BUILD_BENCH "Build benchmarks" ON)
option(PLC_SANITIZE "Build with ASan+UBSan" OFF)
option(PLC_FUZZ "Build the libFuzzer targets (clang; implies ASan+UBSan)" OFF)
if(PLC_FUZZ)
  set(PLC_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_compile_options(-Wall -Wextra)
# For the CPU that builds it: 3 to 9% faster lightcuts iterations (docs/results.md), but the
# binaries may not run on another CPU (a package, nodes of a cluster sharing one build), so
# it is off unless asked for: cmake -DPLC_NATIVE=ON, or `make PLC_NATIVE=ON`.
option(PLC_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
if(PLC_NATIVE AND NOT PLC_SANITIZE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native PLC_HAS_MARCH_NATIVE)
  if(PLC_HAS_MARCH_NATIVE)
    # No fused multiply-adds: the kernels' SSE lanes (lightcuts/bounds.h, lightcut.h) then give
    # exactly the scalar code's values there too, as the tests check.
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native> $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
  endif()
endif()
if(PLC_SANITIZE)
  # Any UBSan finding fails the test that hit it (by default UBSan only prints).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  add_compile_definitions(PLC_SANITIZE=1)
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(pugixml REQUIRED)
find_package(assimp REQUIRED)  # PLY meshes of Mitsuba scenes
find_package(ZLIB REQUIRED)  # Mitsuba's serialized meshes
find_package(draco REQUIRED)  # glTF's KHR_draco_mesh_compression
find_package(meshoptimizer REQUIRED)  # glTF's EXT_meshopt_compression
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)  # header-only (Debian's libtinygltf-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

file(GLOB_RECURSE PLC_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/src/core/*.cpp ${CMAKE_SOURCE_DIR}/src/scene/*.cpp
     ${CMAKE_SOURCE_DIR}/src/accel/*.cpp ${CMAKE_SOURCE_DIR}/src/vpl/*.cpp
     ${CMAKE_SOURCE_DIR}/src/lightcuts/*.cpp ${CMAKE_SOURCE_DIR}/src/render/*.cpp
     ${CMAKE_SOURCE_DIR}/src/image/*.cpp)
add_library(plc_lib STATIC ${PLC_LIB_SOURCES})
target_include_directories(plc_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_include_directories(plc_lib SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
# The scene-file parsers are not on any hot path: -O1 halves their (tinygltf's) build time.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/scene/gltf_loader.cpp ${CMAKE_SOURCE_DIR}/src/scene/mitsuba_loader.cpp
                              PROPERTIES COMPILE_OPTIONS -O1)
endif()
target_link_libraries(plc_lib PUBLIC embree TBB::tbb OpenEXR::OpenEXR tinyobjloader::tinyobjloader
                      nlohmann_json::nlohmann_json fmt::fmt PkgConfig::STB pugixml::pugixml assimp::assimp ZLIB::ZLIB
                      draco::draco meshoptimizer::meshoptimizer)

file(GLOB PLC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp ${CMAKE_SOURCE_DIR}/src/dist/*.cpp)
add_executable(plc ${PLC_CLI_SOURCES})
target_link_libraries(plc PRIVATE plc_lib CLI11::CLI11)
# The command line, its JSON options and checkpoints are glue around the renderers (CLI11 and
# nlohmann::json templates): -O1 takes a third off their build, on `make test`'s critical path.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set_source_files_properties(${PLC_CLI_SOURCES} ${CMAKE_SOURCE_DIR}/src/render/checkpoint.cpp
                              PROPERTIES COMPILE_OPTIONS -O1)
endif()
# MPI is optional: with it, `mpirun -n P plc render ...` spreads iterations over ranks
# (src/dist); without it plc is the same single-process renderer. PLC_MPI=OFF leaves it out.
option(PLC_MPI "Build MPI distribution when an MPI library is found" ON)
if(PLC_MPI AND NOT PLC_FUZZ)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  target_compile_definitions(plc PRIVATE PLC_HAVE_MPI=1)
  target_link_libraries(plc PRIVATE MPI::MPI_CXX)
  message(STATUS "plc: MPI found: mpirun -n P plc render spreads iterations over ranks")
endif()
target_compile_definitions(plc PRIVATE PLC_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")

# Kept honest for the GPU: with nvcc present, one CUDA TU instantiates the kernel headers.
# It is a compile check only (no GPU is needed); -Werror makes a host-only call from kernel
# code (STL, exceptions, virtual calls) an error rather than a warning.
option(PLC_CUDA_CHECK "Compile the CUDA kernel-header check when nvcc is found" ON)
if(PLC_CUDA_CHECK)
  if(NOT DEFINED CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
    set(ENV{CUDACXX} /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(CMAKE_CUDA_ARCHITECTURES 90)
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)  # CMake 3.25 knows no CUDA20 dialect for nvcc 13
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    add_library(plc_cuda_check OBJECT ${CMAKE_SOURCE_DIR}/src/cuda/kernel_check.cu)
    target_include_directories(plc_cuda_check PRIVATE ${CMAKE_SOURCE_DIR}/src)
    target_compile_options(plc_cuda_check PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Werror=all-warnings>)
    message(STATUS "plc: nvcc found (${CMAKE_CUDA_COMPILER}): compiling the CUDA kernel-header check for sm_90")
  else()
    message(STATUS "plc: no nvcc: skipping the CUDA kernel-header check")
  endif()
endif()

if(PLC_FUZZ)
  add_subdirectory(fuzz)
endif()
if(PLC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLC_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# What `make test` builds: the command, the test binaries and the CUDA compile check (not
# the benchmarks).
add_custom_target(plc_test_deps)
add_dependencies(plc_test_deps plc)
if(TARGET plc_cuda_check)
  add_dependencies(plc_test_deps plc_cuda_check)
endif()
if(PLC_BUILD_TESTS)
  foreach(t plc_unit_tests plc_stat_tests plc_golden_tests plc_slow_tests plc_mpi_tests)
    if(TARGET ${t})
      add_dependencies(plc_test_deps ${t})
    endif()
  endforeach()
endif()
