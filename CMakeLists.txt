# kickscope: offline analysis of robot-soccer match logs, with a simulator and the robot firmware it checks.
cmake_minimum_required(VERSION 3.25)
# The default build type's debug information is line tables only (-g1): backtraces, perf and sanitizer reports
# name functions, files and lines; a debugger sees no local variables (-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g
# -DNDEBUG" gives full information). The code is the same either way (debug information never changes it); the
# compile takes about a fifth less time.
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "C flags of the RelWithDebInfo build")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "C++ flags of the RelWithDebInfo build")
project(kickscope VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(KICKSCOPE_WERROR "Treat warnings as errors in kickscope's own targets" ON)
option(KICKSCOPE_BUILD_TESTS "Build the test suite" ON)
option(KICKSCOPE_BUILD_BENCH "Build the benchmarks (scripts/bench.sh turns this on)" OFF)
# Unity build: each target's sources are compiled a few at a time as one translation unit, so the heavy headers
# (Eigen, Boost.Program_options, nlohmann/json, protobuf, GoogleTest) are parsed and their templates instantiated
# once per batch instead of once per file. A clean build of the command and the tests takes about half the time.
# Every file still compiles on its own (KICKSCOPE_UNITY=OFF).
option(KICKSCOPE_UNITY "Unity build of kickscope's own targets" ON)
set(KICKSCOPE_UNITY_BATCH_SIZE 8 CACHE STRING "Source files per unity translation unit")
set(KICKSCOPE_SANITIZE "" CACHE STRING "Sanitizers for all targets, e.g. address,undefined")

option(KICKSCOPE_FUZZ "Build libFuzzer targets (needs clang); instruments every target for coverage" OFF)
if(KICKSCOPE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(KICKSCOPE_SANITIZE)
  # -fno-sanitize=vptr: the firmware and core/control are built without RTTI (as on a microcontroller), so
  # UBSan's dynamic-type check cannot work across them.
  add_compile_options(-fsanitize=${KICKSCOPE_SANITIZE} -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${KICKSCOPE_SANITIZE} -fno-sanitize=vptr)
endif()

# Warnings for our own targets only; generated protobuf code gets none of them. Also the unity build setting:
# every own target goes through here. In a unity batch a .cpp file is an included file, so GCC's
# -Wsubobject-linkage (meant for headers) would flag a class holding a member of a type from the file's anonymous
# namespace; it is off there.
function(kickscope_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                           -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  if(KICKSCOPE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(KICKSCOPE_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${KICKSCOPE_UNITY_BATCH_SIZE})
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    endif()
  endif()
endfunction()

# Profile-guided optimisation of the import path: scripts/build.sh builds with GENERATE, runs a training import
# (scripts/pgo_train.sh) that writes the profile into KICKSCOPE_PGO_DIR, and rebuilds the same tree with USE.
# Only the code an import runs is instrumented (kickscope_pgo below); everything else is built once.
set(KICKSCOPE_PGO "OFF" CACHE STRING "Profile-guided optimisation of the import path: OFF, GENERATE or USE")
set_property(CACHE KICKSCOPE_PGO PROPERTY STRINGS OFF GENERATE USE)
set(KICKSCOPE_PGO_DIR "${CMAKE_BINARY_DIR}/pgo" CACHE PATH "Where the training run writes the profile")
if(NOT KICKSCOPE_PGO MATCHES "^(OFF|GENERATE|USE)$")
  message(FATAL_ERROR "KICKSCOPE_PGO must be OFF, GENERATE or USE, not '${KICKSCOPE_PGO}'")
endif()
# Instruments target (or, with SOURCES, only those of its files) in the GENERATE stage and compiles it with the
# profile in the USE stage. -fprofile-update=atomic: the import runs several threads over the same code.
# USE: a function the training did not run is optimised as without a profile (-fprofile-partial-training); a
# file edited after the training only loses its profile (-Wno-coverage-mismatch); and GCC 12's
# -Wmaybe-uninitialized gives false positives on std::optional copies after the profile's inlining (the other
# builds keep the warning as an error).
function(kickscope_pgo target)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  if(KICKSCOPE_PGO STREQUAL "GENERATE")
    set(opts -fprofile-generate=${KICKSCOPE_PGO_DIR} -fprofile-update=atomic)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "STATIC_LIBRARY")
      target_link_options(${target} INTERFACE -fprofile-generate=${KICKSCOPE_PGO_DIR})
    else()
      target_link_options(${target} PRIVATE -fprofile-generate=${KICKSCOPE_PGO_DIR})
    endif()
  elseif(KICKSCOPE_PGO STREQUAL "USE")
    set(opts -fprofile-use=${KICKSCOPE_PGO_DIR} -fprofile-partial-training -Wno-missing-profile
             -Wno-coverage-mismatch -Wno-maybe-uninitialized)
  else()
    return()
  endif()
  if(ARG_SOURCES)
    # Options of single files: those files are compiled on their own, outside the target's unity batches.
    set_source_files_properties(${ARG_SOURCES} TARGET_DIRECTORY ${target} PROPERTIES COMPILE_OPTIONS "${opts}"
                                                                                  SKIP_UNITY_BUILD_INCLUSION ON)
  else()
    target_compile_options(${target} PRIVATE ${opts})
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# Protobuf and SQLite are linked from Debian's static archives (both -dev packages ship them): calls into them
# then skip the PLT and the shared objects' interposable entry points. Measured on the import of a 30-minute
# log (alternating binaries, 12 and 14 pairs): 7 % less CPU and 5 % less wall time, almost all of it SQLite's.
set(Protobuf_USE_STATIC_LIBS ON)
find_package(Protobuf REQUIRED)
find_package(ZLIB REQUIRED)
find_package(SQLite3 REQUIRED)
find_library(SQLITE3_STATIC_LIBRARY libsqlite3.a)
if(SQLITE3_STATIC_LIBRARY)
  set_target_properties(SQLite::SQLite3 PROPERTIES IMPORTED_LOCATION ${SQLITE3_STATIC_LIBRARY}
                                                   INTERFACE_LINK_LIBRARIES "Threads::Threads;${CMAKE_DL_LIBS};m")
endif()
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# OpenCV: only core and imgproc (Debian's per-module -dev packages ship no CMake config). Image files go through
# libpng and TurboJPEG (reports/image_io.h): OpenCV's imgcodecs loads about 120 shared libraries at start-up.
find_package(PNG REQUIRED)
find_path(TURBOJPEG_INCLUDE_DIR turbojpeg.h REQUIRED)
find_library(TURBOJPEG_LIBRARY turbojpeg REQUIRED)
add_library(TurboJPEG::TurboJPEG UNKNOWN IMPORTED)
set_target_properties(TurboJPEG::TurboJPEG PROPERTIES IMPORTED_LOCATION ${TURBOJPEG_LIBRARY}
                                                      INTERFACE_INCLUDE_DIRECTORIES ${TURBOJPEG_INCLUDE_DIR})
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(OpenCV::${module} UNKNOWN IMPORTED)
  set_target_properties(OpenCV::${module} PROPERTIES IMPORTED_LOCATION ${OPENCV_${module}_LIBRARY}
                                                     INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
endforeach()

# One static library per folder from <folder>/src/*.cpp, public headers in <folder>/include/kickscope/<folder>/.
function(kickscope_library name folder)
  cmake_parse_arguments(ARG "" "" "DEPS;SOURCES" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/src/*.cpp)
  if(NOT srcs AND NOT ARG_SOURCES)
    # A folder with headers only: give the static library one empty translation unit from the build tree.
    set(srcs ${CMAKE_BINARY_DIR}/${name}_headers_only.cpp)
    file(WRITE ${srcs} "// ${name} has no source files yet.\n")
  endif()
  add_library(${name} STATIC ${srcs} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/${folder}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  kickscope_warnings(${name})
endfunction()

foreach(dir core platform firmware importers analyzer pipeline reports sim vision evaluation cli)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(KICKSCOPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KICKSCOPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
