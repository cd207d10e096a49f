# Tests: one GoogleTest executable per folder tests/<area>/ (linking kickscope_<area>), each test a CTest test.
find_package(GTest REQUIRED)
include(GoogleTest)

set(KICKSCOPE_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The read-only shared folder (real data)")

# Labels and timeouts from measured times (tests/test_times.txt, written by scripts/test_times.sh from a run of
# scripts/test.sh): a test is `fast` under 5 s and `slow` from 5 s, and its timeout is three times its time, never
# under KICKSCOPE_TEST_MIN_TIMEOUT seconds (a process start on a busy 2-core machine can take a second or two). In a
# sanitizer build the times of that build are used where measured, else KICKSCOPE_TEST_SANITIZER_SLOWDOWN times
# the normal ones. A test not in the table counts as 0 ms: a new test over the floor fails by its timeout until its
# time is recorded.
set(KICKSCOPE_TEST_TIMES ${CMAKE_CURRENT_SOURCE_DIR}/test_times.txt)
set(KICKSCOPE_TEST_MIN_TIMEOUT 10)
set(KICKSCOPE_TEST_SANITIZER_SLOWDOWN 5)
if(KICKSCOPE_SANITIZE)
  set(KICKSCOPE_TEST_SANITIZED 1)
else()
  set(KICKSCOPE_TEST_SANITIZED 0)
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${KICKSCOPE_TEST_TIMES})
file(STRINGS ${KICKSCOPE_TEST_TIMES} kickscope_test_time_lines REGEX "^[^#]")
foreach(line IN LISTS kickscope_test_time_lines)
  string(REGEX MATCHALL "[^ \t]+" fields "${line}")
  list(GET fields 0 name)
  list(GET fields 1 ms)
  set(kickscope_test_ms_${name} ${ms})
  list(LENGTH fields n)
  if(n GREATER 2)
    list(GET fields 2 ms)
    set(kickscope_test_sms_${name} ${ms})
  endif()
endforeach()

# Label and timeout of a test added with add_test (the discovered GoogleTest tests get theirs from
# test_properties.cmake.in, by the same rule), plus the extra labels given.
function(kickscope_test_timing name)
  set(ms 0)
  if(DEFINED kickscope_test_ms_${name})
    set(ms ${kickscope_test_ms_${name}})
  endif()
  if(KICKSCOPE_TEST_SANITIZED)
    if(DEFINED kickscope_test_sms_${name})
      set(ms ${kickscope_test_sms_${name}})
    else()
      math(EXPR ms "${ms} * ${KICKSCOPE_TEST_SANITIZER_SLOWDOWN}")
    endif()
  endif()
  math(EXPR timeout "(3 * ${ms} + 999) / 1000")
  if(timeout LESS KICKSCOPE_TEST_MIN_TIMEOUT)
    set(timeout ${KICKSCOPE_TEST_MIN_TIMEOUT})
  endif()
  if(ms LESS 5000)
    set(speed fast)
  else()
    set(speed slow)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${ARGN};${speed}" TIMEOUT ${timeout})
endfunction()
set(KICKSCOPE_TEST_EXES)

# Test programs are glue around the libraries they test, which keep the build type's flags: the tests' own files
# are compiled with less optimisation and line tables only (enough for a backtrace), which takes about a third of
# the time of -O2 -g (measured on the unity batch of tests/importers: 34 s at -O2 -g, 22 s at -O1 -g1). Under the
# sanitizers they are compiled at -O0 (the libraries at -O1): 47 s -> 15 s for that batch (measured with clang).
if(KICKSCOPE_SANITIZE)
  set(kickscope_default_test_flags -O0 -g1)
else()
  set(kickscope_default_test_flags -O1 -g1)
endif()
set(KICKSCOPE_TEST_FLAGS "${kickscope_default_test_flags}" CACHE STRING
    "Compile options of the test programs' own files (after the build type's; e.g. -O0 -g to debug a test)")
function(kickscope_test_program exe)
  kickscope_warnings(${exe})
  target_compile_options(${exe} PRIVATE ${KICKSCOPE_TEST_FLAGS})
endfunction()

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(area ${dir} NAME)
  if(area STREQUAL "fuzz" OR area STREQUAL "support")
    continue()
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  set(exe kickscope_test_${area})
  add_executable(${exe} ${srcs})
  kickscope_test_program(${exe})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE GTest::gtest GTest::gtest_main GTest::gmock)
  # Low-level areas link only their own library (a half-written folder elsewhere cannot break them); the
  # others link every library, for tests that cross folders (accuracy against the simulator, ...).
  if(area STREQUAL "core" OR area STREQUAL "control" OR area STREQUAL "wire")
    set(libs core)
  elseif(area STREQUAL "firmware")
    set(libs firmware)
  elseif(area STREQUAL "importers" OR area STREQUAL "cli")
    set(libs importers)
  elseif(area STREQUAL "refstats")
    set(libs analyzer)
  elseif(area STREQUAL "refstats_sim")
    set(libs analyzer importers sim)
  else()
    set(libs core firmware importers analyzer pipeline reports sim vision evaluation)
  endif()
  foreach(lib ${libs})
    if(TARGET kickscope_${lib})
      target_link_libraries(${exe} PRIVATE kickscope_${lib})
    endif()
  endforeach()
  target_compile_definitions(${exe} PRIVATE KICKSCOPE_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                                            KICKSCOPE_SHARED_DIR="${KICKSCOPE_SHARED_DIR}"
                                            KICKSCOPE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(TARGET kickscope AND NOT area MATCHES "^(core|control|wire|firmware|importers|refstats)$")
    add_dependencies(${exe} kickscope)
    target_compile_definitions(${exe} PRIVATE KICKSCOPE_EXE="$<TARGET_FILE:kickscope>")
  endif()
  gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
  list(APPEND KICKSCOPE_TEST_EXES ${exe})
endforeach()
# After the discovered tests' own files (CTest includes these in order): labels fast/slow and timeouts.
configure_file(test_properties.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/test_properties.cmake @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/test_properties.cmake)

add_subdirectory(fuzz)

# The project's own controller regression gate: every stored run in data/runs/ against its baseline.
if(TARGET kickscope)
  file(GLOB stored_runs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/runs/*.json)
  add_test(NAME regress_stored_runs
           COMMAND kickscope regress ${stored_runs} --junit ${CMAKE_BINARY_DIR}/regress-junit.xml)
  kickscope_test_timing(regress_stored_runs regress)
endif()
