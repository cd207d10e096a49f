# Fuzz targets: fuzz_<name>.cpp defines LLVMFuzzerTestOneInput. Always built as replay programs that run the
# seed corpus (tests/fuzz/corpus/<name>/) and every past crash (data/fuzz/<name>/) in CTest; with
# -DKICKSCOPE_FUZZ=ON and clang, also as libFuzzer binaries kickscope_fuzz_<name> (see the README).
set(fuzz_libs_ssl_log kickscope_importers)
set(fuzz_libs_messages kickscope_importers)
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${stem})
  if(DEFINED fuzz_libs_${name})
    set(libs ${fuzz_libs_${name}})
  else()
    set(libs kickscope_importers kickscope_analyzer)
  endif()
  add_executable(kickscope_fuzz_replay_${name} ${src} replay_main.cpp)
  kickscope_warnings(kickscope_fuzz_replay_${name})
  target_link_libraries(kickscope_fuzz_replay_${name} PRIVATE ${libs})
  add_test(NAME fuzz_replay_${name}
           COMMAND kickscope_fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_SOURCE_DIR}/data/fuzz/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 300)
  if(KICKSCOPE_FUZZ)
    add_executable(kickscope_fuzz_${name} ${src})
    target_compile_options(kickscope_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(kickscope_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(kickscope_fuzz_${name} PRIVATE ${libs})
  endif()
endforeach()
