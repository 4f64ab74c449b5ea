# Micro-benchmarks (Google Benchmark) and the end-to-end benchmark (prints JSON).
file(GLOB PLC_MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro_*.cpp)
add_executable(plc_bench ${PLC_MICRO_SOURCES})
target_link_libraries(plc_bench PRIVATE plc_lib benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(plc_bench PRIVATE PLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(plc_e2e ${CMAKE_CURRENT_SOURCE_DIR}/e2e.cpp)
target_link_libraries(plc_e2e PRIVATE plc_lib)
target_compile_definitions(plc_e2e PRIVATE PLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# With MPI: the communication of a distributed render (mpirun -n 2 build/bench/plc_mpi_comm).
if(MPI_CXX_FOUND)
  add_executable(plc_mpi_comm ${CMAKE_CURRENT_SOURCE_DIR}/mpi_comm.cpp)
  target_link_libraries(plc_mpi_comm PRIVATE MPI::MPI_CXX)
endif()

# The share of a lightcuts iteration's time that its rays take (build/bench/plc_ray_replay SCENE).
add_executable(plc_ray_replay ${CMAKE_CURRENT_SOURCE_DIR}/ray_replay.cpp ${CMAKE_SOURCE_DIR}/src/cli/options_json.cpp
                              ${CMAKE_SOURCE_DIR}/src/cli/cli_util.cpp)
target_link_libraries(plc_ray_replay PRIVATE plc_lib)

# Shadow rays one by one and in packets of 8 (build/bench/plc_packets [SCENE]).
add_executable(plc_packets ${CMAKE_CURRENT_SOURCE_DIR}/packets.cpp)
target_link_libraries(plc_packets PRIVATE plc_lib)
target_compile_definitions(plc_packets PRIVATE PLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
