# libFuzzer targets (clang only): `make fuzz` builds them, `make fuzz-run` runs each for a while.
foreach(target scene_json_fuzzer obj_mtl_fuzzer mitsuba_xml_fuzzer gltf_fuzzer serialized_fuzzer)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_link_libraries(${target} PRIVATE plc_lib)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
