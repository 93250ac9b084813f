# Warnings and optimisation flags as INTERFACE targets: every agvsim target
# links agvsim::warnings, so no target sets flags of its own.
# (-Wnull-dereference is left out: at -O2 GCC 12 reports false positives
# inside libstdc++ strings inlined from CLI11.)
add_library(agvsim_warnings INTERFACE)
add_library(agvsim::warnings ALIAS agvsim_warnings)
target_compile_options(agvsim_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  -Wimplicit-fallthrough
  # GCC 12 at -O3 reports "literal" + std::string as overlapping memcpy (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

add_library(agvsim_options INTERFACE)
add_library(agvsim::options ALIAS agvsim_options)
target_compile_options(agvsim_options INTERFACE
  $<$<CONFIG:Release>:-O3>)
if(AGVSIM_NATIVE)
  target_compile_options(agvsim_options INTERFACE -march=native)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer (preset "sanitize"; the fuzz
# targets too). Every agvsim target links agvsim::warnings or agvsim::options,
# so both carry it and no object is left uninstrumented. The first error ends
# the program: a report that scrolls by in a passing test would be missed.
add_library(agvsim_sanitize INTERFACE)
add_library(agvsim::sanitize ALIAS agvsim_sanitize)
if(AGVSIM_SANITIZE OR AGVSIM_FUZZ)
  set(agvsim_sanitizers address,undefined)
  if(AGVSIM_FUZZ)
    # Coverage feedback for libFuzzer in the libraries; fuzz/ links the fuzzer's main.
    string(APPEND agvsim_sanitizers ",fuzzer-no-link")
  endif()
  set(agvsim_sanitize_flags -fsanitize=${agvsim_sanitizers} -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  # GCC 12 with -fsanitize=address warns that std::regex's std::function members
  # "may be used uninitialized" inside libstdc++ (a false positive of the instrumentation).
  target_compile_options(agvsim_sanitize INTERFACE ${agvsim_sanitize_flags}
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(agvsim_sanitize INTERFACE ${agvsim_sanitize_flags})
  target_link_libraries(agvsim_warnings INTERFACE agvsim_sanitize)
  target_link_libraries(agvsim_options INTERFACE agvsim_sanitize)
endif()

# Installed and exported with the libraries: a static library's private
# links are part of what a consumer links (cmake/agvsimConfig.cmake.in).
foreach(flags IN ITEMS warnings options sanitize)
  set_target_properties(agvsim_${flags} PROPERTIES EXPORT_NAME ${flags})
  install(TARGETS agvsim_${flags} EXPORT agvsimTargets)
endforeach()

# Creates library agvsim::<name> from <folder>/src/*.cpp with public headers
# under <folder>/include/agvsim/<name>/, installed (cmake --install) with
# its headers and exported as agvsim::<name> for find_package(agvsim).
function(agvsim_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  add_library(agvsim_${name} ${sources})
  add_library(agvsim::${name} ALIAS agvsim_${name})
  set_target_properties(agvsim_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(agvsim_${name} PUBLIC
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>" "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  target_link_libraries(agvsim_${name}
    PUBLIC ${ARG_DEPS}
    PRIVATE agvsim::warnings agvsim::options ${ARG_PRIVATE_DEPS})
  install(TARGETS agvsim_${name} EXPORT agvsimTargets)
  install(DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/include/" TYPE INCLUDE)
endfunction()
