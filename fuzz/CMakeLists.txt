# libFuzzer targets for the input readers (AGVSIM_FUZZ=ON, preset "fuzz",
# driven by fuzz/run.sh). Each fuzz/<target>_fuzz.cpp becomes one program;
# its seeds are fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AGVSIM_FUZZ needs clang (libFuzzer): configure with the preset 'fuzz' "
                      "or -DCMAKE_CXX_COMPILER=clang++ (apt-get install clang libclang-rt-14-dev)")
endif()

file(GLOB fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp")
add_custom_target(agvsim_fuzz_targets)
foreach(source IN LISTS fuzz_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE agvsim::io agvsim::core agvsim::graph fmt::fmt
                        agvsim::warnings agvsim::options)
  if(name MATCHES "^model_")  # the model readers load learners through the runner
    target_link_libraries(${name} PRIVATE agvsim::runner agvsim::policies)
  endif()
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE AGVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(agvsim_fuzz_targets ${name})
endforeach()
