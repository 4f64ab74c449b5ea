find_package(GTest REQUIRED)
include(GoogleTest)

# The helpers every test binary links, compiled once.
add_library(plc_test_util STATIC ${CMAKE_CURRENT_SOURCE_DIR}/test_util.cpp)
target_link_libraries(plc_test_util PUBLIC plc_lib GTest::gtest)
target_include_directories(plc_test_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(plc_test_util PRIVATE PLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                 PLC_BINARY="$<TARGET_FILE:plc>")
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(plc_test_util PRIVATE -O1)
endif()

# Each folder is one test binary; its tests carry the folder's name as a ctest label.
# tests/slow holds the long statistical runs: label "slow", run by `make test-slow` only.
function(plc_test_binary name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE plc_test_util plc_lib GTest::gtest GTest::gtest_main)
  # The tests' own code is light (the renderers they run are in plc_lib, optimized fully):
  # -O1 builds it in much less time, which `make test` on a fresh machine mostly spends.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${name} PRIVATE -O1)
  endif()
  target_compile_definitions(${name} PRIVATE PLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             PLC_BINARY="$<TARGET_FILE:plc>")
  add_dependencies(${name} plc)
  # One precompiled header, built with the unit tests and reused by the other binaries, for
  # what most test files include (GoogleTest and the scene, tracer and renderer headers).
  if(name STREQUAL "plc_unit_tests")
    target_precompile_headers(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test_pch.h)
  else()
    target_precompile_headers(${name} REUSE_FROM plc_unit_tests)
  endif()
  # COST: ctest starts the long statistical tests first and fills in with the short unit
  # tests, so that no long test starts last on a fresh build (which has no timing history).
  if(dir STREQUAL "unit")
    set(cost 1)
  else()
    set(cost 10)
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${dir}." PROPERTIES LABELS ${dir} COST ${cost} DISCOVERY_TIMEOUT 60)
endfunction()

plc_test_binary(plc_unit_tests unit)
plc_test_binary(plc_stat_tests stat)
plc_test_binary(plc_golden_tests golden)
plc_test_binary(plc_slow_tests slow)
# 2-rank runs of plc under mpirun, when plc is built with MPI and mpiexec is there.
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  plc_test_binary(plc_mpi_tests mpi)
  target_compile_definitions(plc_mpi_tests PRIVATE PLC_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# tools/bias_check.py over independent renders (--seeds) on the furnace, against its exact
# answer (tests/tools/bias_check_test.py).
add_test(NAME suite.BiasCheckIndependentRenders
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/tools/bias_check_test.py $<TARGET_FILE:plc> ${CMAKE_SOURCE_DIR})
set_tests_properties(suite.BiasCheckIndependentRenders PROPERTIES LABELS suite COST 10 TIMEOUT 120)
# tools/bias_check.py --path (the reference's own noise taken out) on the furnace, against the
# exact answer (tests/tools/bias_check_reference_noise_test.py).
add_test(NAME suite.BiasCheckReferenceNoise
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/tools/bias_check_reference_noise_test.py $<TARGET_FILE:plc>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(suite.BiasCheckReferenceNoise PROPERTIES LABELS suite COST 3 TIMEOUT 120)

# tools/export_mitsuba.py --serialized against its OBJ export: the same scene, the same image
# (tests/tools/export_mitsuba_serialized_test.py).
add_test(NAME tools.ExportMitsubaSerialized
         COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/tools/export_mitsuba_serialized_test.py $<TARGET_FILE:plc>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(tools.ExportMitsubaSerialized PROPERTIES COST 2 TIMEOUT 120)

# The equal-time suite (tools/equal_time.sh, `make experiment-equal-time`) in its smoke
# version: a tiny reference, both methods for seconds, the table and the ratio rows.
add_test(NAME suite.EqualTimeSmoke
         COMMAND ${CMAKE_COMMAND} -E env PLC=$<TARGET_FILE:plc>
                 bash ${CMAKE_SOURCE_DIR}/tools/equal_time.sh --smoke --out ${CMAKE_BINARY_DIR}/suite-smoke)
set_tests_properties(suite.EqualTimeSmoke PROPERTIES LABELS suite COST 12 TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "\\| sunpatch \\| [0-9]+ \\| [0-9.]+ \\| [0-9]+\\.[0-9][0-9] \\|")
