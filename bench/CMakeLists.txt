# Micro-benchmarks (Google Benchmark) and the end-to-end benchmark (prints JSON).
file(GLOB PLC_MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro_*.cpp)
add_executable(plc_bench ${PLC_MICRO_SOURCES})
target_link_libraries(plc_bench PRIVATE plc_lib benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(plc_bench PRIVATE PLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(plc_e2e ${CMAKE_CURRENT_SOURCE_DIR}/e2e.cpp)
target_link_libraries(plc_e2e PRIVATE plc_lib)
target_compile_definitions(plc_e2e PRIVATE PLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
