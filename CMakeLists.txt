cmake_minimum_required(VERSION 3.25)
project(facet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(FACET_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")
option(FACET_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FACET_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only; tools/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# No implicit FMA contraction: whether GCC fuses a * b + c depends on what it inlined where,
# so one expression could round differently in two call sites or two builds. Fused
# multiply-adds are written where they are wanted (Ops::fma, std::fma); docs/design.md
# section 10.
add_compile_options(-ffp-contract=off)
if(FACET_SANITIZE)
  add_compile_options(-fsanitize=${FACET_SANITIZE} -fno-omit-frame-pointer -g1)  # -g1: line tables for reports
  add_link_options(-fsanitize=${FACET_SANITIZE})
endif()
if(FACET_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FACET_BUILD_FUZZERS needs clang, which ships libFuzzer: configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-14 (Debian packages clang-14, libclang-rt-14-dev), as tools/fuzz.sh does")
  endif()
  # Coverage feedback from every object, the libraries included; the targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=fuzzer-no-link)
endif()

# --- dependencies: Debian 12 packages, installed by tools/install-deps.sh -------------
macro(facet_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "facet needs ${pkg} (Debian package ${debian}); run tools/install-deps.sh")
  endif()
endmacro()

facet_require(xtl xtl-dev)  # Debian's xsimd target links `xtl` without finding it
facet_require(xsimd libxsimd-dev)
facet_require(TBB libtbb-dev)
facet_require(glm libglm-dev)
facet_require(nlohmann_json nlohmann-json3-dev)
facet_require(CLI11 libcli11-dev)
facet_require(doctest doctest-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYOBJ QUIET IMPORTED_TARGET tinyobjloader)
if(NOT TINYOBJ_FOUND)
  message(FATAL_ERROR "facet needs tinyobjloader (Debian package libtinyobjloader-dev); run tools/install-deps.sh")
endif()
find_path(STB_INCLUDE_DIR stb/stb_image_write.h)
if(NOT STB_INCLUDE_DIR)
  message(FATAL_ERROR "facet needs stb_image_write.h (Debian package libstb-dev); run tools/install-deps.sh")
endif()

# --- the core library: one folder per pipeline stage, no I/O dependencies ------------
set(FACET_STAGES base scene simd shading records geometry binning tile resolve kernels renderer
                 reference raytrace compare)
set(FACET_SOURCES)
foreach(stage ${FACET_STAGES})
  file(GLOB stage_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/${stage}/*.cpp)
  list(APPEND FACET_SOURCES ${stage_sources})
endforeach()
add_library(facet STATIC ${FACET_SOURCES})
target_include_directories(facet PUBLIC include PRIVATE lib)
target_link_libraries(facet PUBLIC TBB::tbb PRIVATE xsimd glm::glm)

# Kernels are written once and compiled per ISA: lib/kernels/kernels_<isa>.cpp gets the -m
# flags of its row in lib/base/isa_features.def, the table isa_supported() checks at run
# time; the rest stays baseline x86-64.
file(STRINGS lib/base/isa_features.def FACET_ISA_ROWS REGEX "^FACET_ISA\\(")
foreach(row ${FACET_ISA_ROWS})
  string(REGEX REPLACE "^FACET_ISA\\(([a-z0-9_]+), \"([^\"]*)\"\\).*$" "\\1;\\2" parsed "${row}")
  list(GET parsed 0 isa)
  list(GET parsed 1 features)
  string(REPLACE " " ";" features "${features}")
  list(TRANSFORM features PREPEND "-m")
  set_source_files_properties(lib/kernels/kernels_${isa}.cpp PROPERTIES COMPILE_OPTIONS "${features}")
  message(STATUS "facet: kernels_${isa}.cpp built with ${features}")
endforeach()

# --- facet_io: scene files, OBJ, PNG -------------------------------------------------
file(GLOB FACET_IO_SOURCES CONFIGURE_DEPENDS lib/io/*.cpp)
add_library(facet_io STATIC ${FACET_IO_SOURCES})
target_include_directories(facet_io PUBLIC include PRIVATE lib ${STB_INCLUDE_DIR})
target_link_libraries(facet_io PUBLIC facet PRIVATE nlohmann_json::nlohmann_json PkgConfig::TINYOBJ)

# --- the command-line program --------------------------------------------------------
file(GLOB FACET_CLI_SOURCES CONFIGURE_DEPENDS tools/facet/*.cpp)
add_executable(facet_cli ${FACET_CLI_SOURCES})
set_target_properties(facet_cli PROPERTIES OUTPUT_NAME facet)
target_include_directories(facet_cli PRIVATE lib)
target_link_libraries(facet_cli PRIVATE facet facet_io CLI11::CLI11 nlohmann_json::nlohmann_json)

# --- the llvmpipe peer: Mesa's llvmpipe on the same scenes (docs/performance.md) ---------
# Optional: built when OSMesa is found (Debian package libosmesa6-dev), for `facet sweep
# --peer llvmpipe` and the benchmark scripts; its test is skipped without it.
pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
if(OSMESA_FOUND)
  file(GLOB FACET_PEER_SOURCES CONFIGURE_DEPENDS bench/llvmpipe_peer/*.cpp)
  add_executable(facet_llvmpipe_peer ${FACET_PEER_SOURCES})
  target_link_libraries(facet_llvmpipe_peer PRIVATE facet facet_io CLI11::CLI11 nlohmann_json::nlohmann_json
                        PkgConfig::OSMESA)
  message(STATUS "facet: OSMesa ${OSMESA_VERSION} found, building facet_llvmpipe_peer")
else()
  message(STATUS "facet: OSMesa not found (Debian package libosmesa6-dev): facet_llvmpipe_peer not built")
endif()

# --- tests: each tests/test_*.cpp is one doctest program, run by ctest ---------------
enable_testing()
add_library(facet_test_main OBJECT tests/support/doctest_main.cpp)
target_link_libraries(facet_test_main PUBLIC doctest::doctest)
file(GLOB FACET_TESTS CONFIGURE_DEPENDS tests/test_*.cpp)
if(NOT OSMESA_FOUND)  # the peer's test needs the peer; ctest reports it skipped instead
  list(FILTER FACET_TESTS EXCLUDE REGEX "test_llvmpipe_peer\\.cpp$")
  add_test(NAME test_llvmpipe_peer COMMAND ${CMAKE_COMMAND} -E echo "skipped: OSMesa not found (libosmesa6-dev)")
  set_tests_properties(test_llvmpipe_peer PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: OSMesa not found")
endif()
file(GLOB FACET_TEST_SUPPORT CONFIGURE_DEPENDS tests/support/*.cpp)
list(FILTER FACET_TEST_SUPPORT EXCLUDE REGEX "doctest_main\\.cpp$")
foreach(test_src ${FACET_TESTS})
  get_filename_component(test_name ${test_src} NAME_WE)
  add_executable(${test_name} ${test_src} ${FACET_TEST_SUPPORT})
  target_include_directories(${test_name} PRIVATE lib tests)
  target_link_libraries(${test_name} PRIVATE facet_test_main facet facet_io xsimd glm::glm
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(${test_name} PRIVATE
    FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FACET_CLI="$<TARGET_FILE:facet_cli>")
  add_dependencies(${test_name} facet_cli)
  add_test(NAME ${test_name} COMMAND ${test_name})
  # Tests of threaded code also run under ThreadSanitizer in CI (.ci/run, -L threads).
  if(test_name MATCHES "^test_(fast_determinism|raytrace|worker_pool)$")
    set_tests_properties(${test_name} PROPERTIES LABELS threads)
  endif()
  # Random scenes against the reference (docs/design.md section 5) and the conformance
  # suite (exactly once, far from the origin, depth and continuity; section 12): bounded in
  # the default run; `ctest -L stress` with FACET_DIFF_SEEDS=N for more.
  if(test_name MATCHES "^test_(differential|exactly_once|far_from_origin|depth_continuity)$")
    set_tests_properties(${test_name} PROPERTIES LABELS stress)
  endif()
endforeach()

# The rasterization rules (fill, near plane, culling, depth, clearing) checked on the fast
# path too, once per ISA (tests/test_reference_rules.cpp; 77 = the CPU lacks the ISA).
foreach(isa scalar sse4.2 avx2 avx512)
  add_test(NAME test_fast_rules_${isa} COMMAND test_reference_rules)
  set_tests_properties(test_fast_rules_${isa} PROPERTIES ENVIRONMENT FACET_RULES_RENDERER=fast:${isa}
                       SKIP_RETURN_CODE 77)
endforeach()

# The fuzz targets' seed corpora and the inputs of crashes once found, replayed without
# libFuzzer in every build (tests/fuzz/replay_main.cpp); tools/fuzz.sh fuzzes with it.
file(GLOB FACET_FUZZ_SOURCES CONFIGURE_DEPENDS tests/fuzz/fuzz_*.cpp)
foreach(fuzz_src ${FACET_FUZZ_SOURCES})
  get_filename_component(fuzz_name ${fuzz_src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" fuzz_target ${fuzz_name})
  add_executable(replay_${fuzz_target} ${fuzz_src} tests/fuzz/replay_main.cpp)
  target_include_directories(replay_${fuzz_target} PRIVATE lib tests)
  target_link_libraries(replay_${fuzz_target} PRIVATE facet facet_io)
  add_test(NAME test_fuzz_${fuzz_target}
           COMMAND replay_${fuzz_target} ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${fuzz_target}
                   ${PROJECT_SOURCE_DIR}/tests/fuzz/regressions/${fuzz_target})
endforeach()

# Structure checks: includes point down the layer order (docs/design.md section 8), and
# each ISA's kernel object keeps its inline code in its own namespace. The symbol check
# needs optimized objects: at -O0 GCC emits xsimd's and the stage headers' inline helpers
# out of line in every file (a debug build is not meant to run on a CPU other than its own).
add_test(NAME test_layers COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_layers.sh ${PROJECT_SOURCE_DIR})
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  add_test(NAME test_isa_symbols
           COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_isa_symbols.sh "$<TARGET_OBJECTS:facet>")
endif()

if(OSMESA_FOUND)
  target_compile_definitions(test_llvmpipe_peer PRIVATE FACET_PEER="$<TARGET_FILE:facet_llvmpipe_peer>")
  add_dependencies(test_llvmpipe_peer facet_llvmpipe_peer)
endif()

# --- fuzz targets: tests/fuzz/fuzz_*.cpp, libFuzzer programs run by tools/fuzz.sh --------
if(FACET_BUILD_FUZZERS)
  foreach(fuzz_src ${FACET_FUZZ_SOURCES})
    get_filename_component(fuzz_name ${fuzz_src} NAME_WE)
    add_executable(${fuzz_name} ${fuzz_src})
    target_include_directories(${fuzz_name} PRIVATE lib tests)
    target_link_libraries(${fuzz_name} PRIVATE facet facet_io)
    target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# --- benchmarks ----------------------------------------------------------------------
if(FACET_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    message(FATAL_ERROR "facet's benchmarks need Google Benchmark (Debian package libbenchmark-dev); "
                        "run tools/install-deps.sh or configure with -DFACET_BUILD_BENCHMARKS=OFF")
  endif()
  file(GLOB FACET_BENCHES CONFIGURE_DEPENDS bench/bench_*.cpp)
  foreach(bench_src ${FACET_BENCHES})
    get_filename_component(bench_name ${bench_src} NAME_WE)
    add_executable(${bench_name} ${bench_src})
    target_include_directories(${bench_name} PRIVATE lib)
    target_link_libraries(${bench_name} PRIVATE facet benchmark::benchmark xsimd glm::glm)
  endforeach()
endif()
