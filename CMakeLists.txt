cmake_minimum_required(VERSION 3.25)
project(facet VERSION 0.1.0 LANGUAGES CXX)

# What is built (README.md, "Embedding the library"; docs/design.md section 7). Everything
# defaults ON when facet is the top-level project and OFF under add_subdirectory, where a
# parent gets the core library alone and needs only xsimd and oneTBB. The build type and
# compile_commands.json are the top-level project's to choose.
option(FACET_BUILD_REFERENCE "Build facet_reference: reference rasterizer, ray tracer, image metrics, book scenes"
       ${PROJECT_IS_TOP_LEVEL})
option(FACET_BUILD_IO "Build facet_io: scene files, OBJ, PNG (needs FACET_BUILD_REFERENCE)" ${PROJECT_IS_TOP_LEVEL})
option(FACET_BUILD_TOOLS "Build the facet command line and the llvmpipe peer (needs FACET_BUILD_IO)"
       ${PROJECT_IS_TOP_LEVEL})
option(FACET_BUILD_TESTS "Build the tests (needs FACET_BUILD_REFERENCE; without FACET_BUILD_IO / TOOLS, the tests of
       those are skipped)" ${PROJECT_IS_TOP_LEVEL})
option(FACET_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(FACET_BUILD_VIEWER "Build facet_viewer, the interactive SDL2 example (with the tools; skipped without SDL2)"
       ${PROJECT_IS_TOP_LEVEL})
option(FACET_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only; tools/fuzz.sh)" OFF)
option(FACET_INSTALL "Generate install rules and the CMake package" ${PROJECT_IS_TOP_LEVEL})
option(FACET_NO_EXCEPTIONS "Build the core library facet with -fno-exceptions -fno-rtti" OFF)
set(FACET_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")
# The kernel rows built (lib/kernels/kernels_<isa>.cpp; docs/design.md section 9): scalar
# always, plus the SIMD rows of the target's architecture. A subset (say "scalar") builds
# for any target and makes a smaller library.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(FACET_ISAS_DEFAULT "scalar;sse4_2;avx2;avx512")
  set(FACET_ISAS_ALLOWED scalar sse4_2 avx2 avx512)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(FACET_ISAS_DEFAULT "scalar;neon")
  set(FACET_ISAS_ALLOWED scalar neon)
else()
  set(FACET_ISAS_DEFAULT "scalar")
  set(FACET_ISAS_ALLOWED scalar)
endif()
set(FACET_ISAS "${FACET_ISAS_DEFAULT}" CACHE STRING
    "Kernel rows to build: scalar plus any of ${FACET_ISAS_ALLOWED} (default: all of them)")
# How the renderer's parallel loops run (include/facet/tasking.hpp): onetbb (oneTBB, and the
# std::thread pool and caller pools too), std_threads (no oneTBB), none (no oneTBB, and no
# thread is ever started: one thread, or the caller's pool).
set(FACET_TASKING onetbb CACHE STRING "Tasking built: onetbb, std_threads or none")
set_property(CACHE FACET_TASKING PROPERTY STRINGS onetbb std_threads none)
if(NOT FACET_TASKING MATCHES "^(onetbb|std_threads|none)$")
  message(FATAL_ERROR "facet: FACET_TASKING must be onetbb, std_threads or none, got '${FACET_TASKING}'")
endif()
if(NOT "scalar" IN_LIST FACET_ISAS)
  message(FATAL_ERROR "facet: FACET_ISAS must include scalar (the fallback row), got '${FACET_ISAS}'")
endif()
if("avx512" IN_LIST FACET_ISAS AND NOT "avx2" IN_LIST FACET_ISAS)  # kernels_avx512.cpp calls the AVX2 batch lighting
  message(FATAL_ERROR "facet: FACET_ISAS has avx512 without avx2, whose batch lighting the avx512 row uses, "
                      "got '${FACET_ISAS}'")
endif()
foreach(isa ${FACET_ISAS})
  if(NOT isa IN_LIST FACET_ISAS_ALLOWED)
    message(FATAL_ERROR "facet: FACET_ISAS has '${isa}', which a ${CMAKE_SYSTEM_PROCESSOR} build cannot have "
                        "(allowed: ${FACET_ISAS_ALLOWED})")
  endif()
endforeach()

macro(facet_needs option needed)
  if(${option} AND NOT ${needed})
    message(FATAL_ERROR "facet: ${option} needs ${needed}=ON")
  endif()
endmacro()
facet_needs(FACET_BUILD_IO FACET_BUILD_REFERENCE)
facet_needs(FACET_BUILD_TOOLS FACET_BUILD_IO)
facet_needs(FACET_BUILD_TESTS FACET_BUILD_REFERENCE)
facet_needs(FACET_BUILD_BENCHMARKS FACET_BUILD_REFERENCE)
facet_needs(FACET_BUILD_FUZZERS FACET_BUILD_IO)

if(PROJECT_IS_TOP_LEVEL)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Directory-scoped: these apply to facet's own targets, not to a parent project's.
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
# Under sanitizers the command-line programs (facet, the llvmpipe peer, the viewer) compile
# at -O1, the level the sanitizers' documentation recommends: their code is option parsing,
# JSON and orchestration, whose instrumented -O2/-O3 builds took 40-120 s of CPU a file (as
# long as the libraries' kernels), while the rendering they run stays in the optimized
# libraries.
function(facet_sanitized_tool target)
  if(FACET_SANITIZE)
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()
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
# Each is looked for next to the target that needs it, so a partial build needs only its own.
macro(facet_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "facet needs ${pkg} (Debian package ${debian}); run tools/install-deps.sh")
  endif()
endmacro()

# Adds a static library from lib/<folder>/*.cpp for each folder, with its public headers
# (include/facet/<name>) as a header file set, installed and exported as facet::<export>.
# The folder lists are the library column of tools/check_layers.sh.
function(facet_library target export)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "FOLDERS;HEADERS")
  set(sources)
  foreach(folder ${arg_FOLDERS})
    file(GLOB folder_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/${folder}/*.cpp)
    list(APPEND sources ${folder_sources})
  endforeach()
  list(TRANSFORM arg_HEADERS PREPEND include/facet/)
  add_library(${target} STATIC ${sources})
  add_library(facet::${export} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export})
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS include FILES ${arg_HEADERS})
  target_include_directories(${target} PRIVATE lib)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# --- the core library facet: the pipeline, scene validation, framebuffer views --------
facet_require(xtl xtl-dev)  # Debian's xsimd target links `xtl` without finding it
facet_require(xsimd libxsimd-dev)
# FACET_TBB: what every target that runs the worker pool links (the pool is inline code).
if(FACET_TASKING STREQUAL "onetbb")
  facet_require(TBB libtbb-dev)
  set(FACET_TBB TBB::tbb)
elseif(FACET_TASKING STREQUAL "std_threads")
  find_package(Threads REQUIRED)
  set(FACET_TBB Threads::Threads)
else()
  set(FACET_TBB)
endif()
facet_library(facet facet
  FOLDERS base scene simd shading records geometry binning tile resolve kernels renderer capi
  HEADERS facet.hpp framebuffer.hpp isa.hpp renderer.hpp scene.hpp shading.hpp status.hpp tasking.hpp quality.hpp
    prepared_scene.hpp scene_view.hpp allocator.hpp facet.h)
# No public header includes oneTBB or xsimd, so both are private; a static library still
# passes oneTBB on to the final link ($<LINK_ONLY:TBB::tbb> in the export), while header-only
# xsimd stays out of the export altogether.
target_link_libraries(facet PRIVATE ${FACET_TBB} $<BUILD_INTERFACE:xsimd>)
# The tasking and the kernel rows built, for lib/base (worker_pool.hpp, isa.cpp) and for
# the in-tree code that includes lib/ headers (tests, tools): no public header reads them.
set(FACET_BUILD_DEFINITIONS FACET_HAS_ONETBB=$<STREQUAL:${FACET_TASKING},onetbb>
    FACET_HAS_THREADS=$<NOT:$<STREQUAL:${FACET_TASKING},none>>)
foreach(isa ${FACET_ISAS})
  string(TOUPPER ${isa} ISA)
  list(APPEND FACET_BUILD_DEFINITIONS FACET_BUILT_${ISA}=1)
endforeach()
target_compile_definitions(facet PUBLIC $<BUILD_INTERFACE:${FACET_BUILD_DEFINITIONS}>)
if(FACET_NO_EXCEPTIONS)
  # The core alone: what it calls that can throw (allocation, thread start) then terminates
  # instead of returning out_of_memory (docs/design.md section 11).
  target_compile_options(facet PRIVATE -fno-exceptions -fno-rtti)
endif()

# Kernels are written once and compiled per ISA: lib/kernels/kernels_<isa>.cpp gets the -m
# flags of its row in lib/base/isa_features.def, the table isa_supported() checks at run
# time; the rest stays the target's baseline (x86-64, or Armv8-A with its Advanced SIMD).
# Rows not in FACET_ISAS are left out of the library (isa_built() says which are in).
foreach(isa sse4_2 avx2 avx512 neon)
  if(NOT isa IN_LIST FACET_ISAS)
    set_source_files_properties(lib/kernels/kernels_${isa}.cpp PROPERTIES HEADER_FILE_ONLY ON)
  endif()
endforeach()
file(STRINGS lib/base/isa_features.def FACET_ISA_ROWS REGEX "^FACET_ISA\\(")
foreach(row ${FACET_ISA_ROWS})
  string(REGEX REPLACE "^FACET_ISA\\(([a-z0-9_]+), \"([^\"]*)\"\\).*$" "\\1;\\2" parsed "${row}")
  list(GET parsed 0 isa)
  list(GET parsed 1 features)
  if(NOT isa IN_LIST FACET_ISAS)
    continue()
  endif()
  string(REPLACE " " ";" features "${features}")
  list(TRANSFORM features PREPEND "-m")
  # Optimized in every configuration: at -O0 GCC 12 cannot compile xsimd 8.1's AVX-512BW
  # select (its mask-blend intrinsics are macros there that cast the batch class), and an
  # unoptimized kernel object would emit its ISA's inline helpers out of line, where the
  # linker may pick them for baseline callers (tools/check_isa_symbols.sh). A parent
  # project's Debug build therefore still gets -O2 kernels.
  if(features)
    message(STATUS "facet: kernels_${isa}.cpp built with ${features}")
  else()
    message(STATUS "facet: kernels_${isa}.cpp built with the target's baseline flags")
  endif()
  list(APPEND features "$<$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>:-O2>")
  set_source_files_properties(lib/kernels/kernels_${isa}.cpp PROPERTIES COMPILE_OPTIONS "${features}")
endforeach()
set(FACET_INSTALLED_TARGETS facet)

# --- facet_reference: the test oracles and the book's scenes -------------------------
if(FACET_BUILD_REFERENCE)
  facet_require(glm libglm-dev)
  facet_library(facet_reference reference
    FOLDERS builtin reference raytrace compare
    HEADERS builtin_scenes.hpp compare.hpp raytrace.hpp reference.hpp)
  # oneTBB: the ray tracer runs on the core's worker pool (lib/base/worker_pool.hpp).
  target_link_libraries(facet_reference PUBLIC facet PRIVATE ${FACET_TBB} $<BUILD_INTERFACE:glm::glm>)
  list(APPEND FACET_INSTALLED_TARGETS facet_reference)
endif()

# --- facet_io: scene files, OBJ, PNG -------------------------------------------------
if(FACET_BUILD_IO)
  facet_require(nlohmann_json nlohmann-json3-dev)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(FACET_TINYOBJ QUIET IMPORTED_TARGET tinyobjloader)
  endif()
  if(NOT FACET_TINYOBJ_FOUND)
    message(FATAL_ERROR "facet_io needs tinyobjloader (Debian package libtinyobjloader-dev) and pkg-config; "
                        "run tools/install-deps.sh or configure with -DFACET_BUILD_IO=OFF")
  endif()
  find_path(STB_INCLUDE_DIR stb/stb_image_write.h)
  if(NOT STB_INCLUDE_DIR)
    message(FATAL_ERROR "facet_io needs stb_image_write.h (Debian package libstb-dev); run tools/install-deps.sh")
  endif()
  facet_library(facet_io io FOLDERS io HEADERS io.hpp)
  target_include_directories(facet_io PRIVATE ${STB_INCLUDE_DIR})
  # facet_reference for make_sphere, which scene files name (private: io.hpp needs only the core).
  target_link_libraries(facet_io PUBLIC facet
                        PRIVATE facet_reference $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> PkgConfig::FACET_TINYOBJ)
  list(APPEND FACET_INSTALLED_TARGETS facet_io)
endif()

# --- the command-line program and the llvmpipe peer -----------------------------------
if(FACET_BUILD_TOOLS)
  facet_require(CLI11 libcli11-dev)
  file(GLOB FACET_CLI_SOURCES CONFIGURE_DEPENDS tools/facet/*.cpp)
  add_executable(facet_cli ${FACET_CLI_SOURCES})
  set_target_properties(facet_cli PROPERTIES OUTPUT_NAME facet)
  facet_sanitized_tool(facet_cli)
  target_include_directories(facet_cli PRIVATE lib)
  target_link_libraries(facet_cli PRIVATE facet facet_reference facet_io ${FACET_TBB} CLI11::CLI11
                        nlohmann_json::nlohmann_json)
  # CLI11 is header-only and most of each command's compile time (about 8 s a file at -O3,
  # more under sanitizers): parsed once for the program's files instead of once per file.
  target_precompile_headers(facet_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
  # `facet sweep` runs gnuplot when it finds it on the PATH at run time (Debian package gnuplot-nox).

  # Mesa's llvmpipe on the same scenes (docs/performance.md). Optional: built when OSMesa
  # is found (Debian package libosmesa6-dev), for `facet sweep --peer llvmpipe` and the
  # benchmark scripts; its test is skipped without it.
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    file(GLOB FACET_PEER_SOURCES CONFIGURE_DEPENDS bench/llvmpipe_peer/*.cpp)
    add_executable(facet_llvmpipe_peer ${FACET_PEER_SOURCES})
    facet_sanitized_tool(facet_llvmpipe_peer)
    target_link_libraries(facet_llvmpipe_peer PRIVATE facet facet_reference facet_io CLI11::CLI11
                          nlohmann_json::nlohmann_json PkgConfig::OSMESA)
    message(STATUS "facet: OSMesa ${OSMESA_VERSION} found, building facet_llvmpipe_peer")
  else()
    message(STATUS "facet: OSMesa not found (Debian package libosmesa6-dev): facet_llvmpipe_peer not built")
  endif()

  # The interactive viewer, an example of embedding (README.md, "An interactive viewer").
  # Optional: built when SDL2 is found (Debian package libsdl2-dev).
  if(FACET_BUILD_VIEWER)
    pkg_check_modules(SDL2 QUIET IMPORTED_TARGET sdl2)
  endif()
  if(SDL2_FOUND)
    file(GLOB FACET_VIEWER_SOURCES CONFIGURE_DEPENDS tools/viewer/*.cpp)
    add_executable(facet_viewer ${FACET_VIEWER_SOURCES})
    facet_sanitized_tool(facet_viewer)
    target_link_libraries(facet_viewer PRIVATE facet facet_reference facet_io CLI11::CLI11 PkgConfig::SDL2)
    message(STATUS "facet: SDL2 ${SDL2_VERSION} found, building facet_viewer")
  elseif(FACET_BUILD_VIEWER)
    message(STATUS "facet: SDL2 not found (Debian package libsdl2-dev): facet_viewer not built")
  endif()
endif()

# --- tests: each tests/test_*.cpp is one doctest program, run by ctest ---------------
# Every program the tests use, with the include paths and libraries they share.
function(facet_test_program target)
  target_include_directories(${target} PRIVATE lib tests)
  target_link_libraries(${target} PRIVATE facet facet_reference ${FACET_TBB} xsimd glm::glm)
  if(TARGET facet_io)
    target_link_libraries(${target} PRIVATE facet_io)
  endif()
endfunction()

if(FACET_BUILD_TESTS)
  facet_require(doctest doctest-dev)
  enable_testing()
  add_library(facet_test_main OBJECT tests/support/doctest_main.cpp)
  target_link_libraries(facet_test_main PUBLIC doctest::doctest)
  file(GLOB FACET_TESTS CONFIGURE_DEPENDS tests/test_*.cpp)
  # A build without the command line or facet_io (the NEON build, .ci/run) registers the
  # tests that need them as skipped, so that the suite's list stays the same.
  macro(facet_skip_test test_src why)
    get_filename_component(skipped_name ${test_src} NAME_WE)
    list(REMOVE_ITEM FACET_TESTS ${test_src})
    add_test(NAME ${skipped_name} COMMAND ${CMAKE_COMMAND} -E echo "skipped: ${why}")
    set_tests_properties(${skipped_name} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: ")
  endmacro()
  foreach(test_src ${FACET_TESTS})
    file(READ ${test_src} test_text)
    if(NOT FACET_BUILD_TOOLS AND test_text MATCHES "FACET_CLI|FACET_PEER")
      facet_skip_test(${test_src} "FACET_BUILD_TOOLS=OFF")
    elseif(NOT FACET_BUILD_IO AND test_text MATCHES "facet/io\\.hpp|nlohmann")
      facet_skip_test(${test_src} "FACET_BUILD_IO=OFF")
    endif()
  endforeach()
  if(FACET_BUILD_TOOLS AND NOT OSMESA_FOUND)  # the peer's test needs the peer; ctest reports it skipped instead
    list(FILTER FACET_TESTS EXCLUDE REGEX "test_llvmpipe_peer\\.cpp$")
    add_test(NAME test_llvmpipe_peer COMMAND ${CMAKE_COMMAND} -E echo "skipped: OSMesa not found (libosmesa6-dev)")
    set_tests_properties(test_llvmpipe_peer PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: OSMesa not found")
  endif()
  # The viewer's test runs it under a virtual X server (Debian packages xvfb, xauth).
  find_program(FACET_XVFB_RUN xvfb-run)
  if(NOT TARGET facet_viewer OR NOT FACET_XVFB_RUN)
    list(FILTER FACET_TESTS EXCLUDE REGEX "test_viewer\\.cpp$")
    if(NOT TEST test_viewer)  # not already skipped above, for want of the command line or io
      add_test(NAME test_viewer COMMAND ${CMAKE_COMMAND} -E echo "skipped: facet_viewer (SDL2) or xvfb-run missing")
      set_tests_properties(test_viewer PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: facet_viewer" LABELS viewer)
    endif()
  endif()
  if(FACET_NO_EXCEPTIONS)  # it checks out_of_memory, which a core without exceptions cannot return
    list(FILTER FACET_TESTS EXCLUDE REGEX "test_out_of_memory\\.cpp$")
    add_test(NAME test_out_of_memory COMMAND ${CMAKE_COMMAND} -E echo "skipped: FACET_NO_EXCEPTIONS")
    set_tests_properties(test_out_of_memory PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: FACET_NO_EXCEPTIONS")
  endif()
  file(GLOB FACET_TEST_SUPPORT CONFIGURE_DEPENDS tests/support/*.cpp)
  list(FILTER FACET_TEST_SUPPORT EXCLUDE REGEX "doctest_main\\.cpp$")
  foreach(test_src ${FACET_TESTS})
    get_filename_component(test_name ${test_src} NAME_WE)
    add_executable(${test_name} ${test_src} ${FACET_TEST_SUPPORT})
    facet_test_program(${test_name})
    target_link_libraries(${test_name} PRIVATE facet_test_main)
    if(FACET_BUILD_IO)
      target_link_libraries(${test_name} PRIVATE nlohmann_json::nlohmann_json)
    endif()
    target_compile_definitions(${test_name} PRIVATE FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # Only the tests that run the command line wait for it, so a few core tests build
    # without it (.ci/run's no-exceptions stage).
    file(READ ${test_src} test_text)
    if(test_text MATCHES "FACET_CLI")
      target_compile_definitions(${test_name} PRIVATE FACET_CLI="$<TARGET_FILE:facet_cli>")
      add_dependencies(${test_name} facet_cli)
    endif()
    if(test_text MATCHES "FACET_C_EXAMPLE")
      target_compile_definitions(${test_name} PRIVATE FACET_C_EXAMPLE="$<TARGET_FILE:facet_c_example>")
      add_dependencies(${test_name} facet_c_example)
    endif()
    add_test(NAME ${test_name} COMMAND ${test_name})
    if(test_name STREQUAL "test_viewer")
      target_compile_definitions(${test_name} PRIVATE FACET_VIEWER="$<TARGET_FILE:facet_viewer>"
                                 FACET_XVFB_RUN="${FACET_XVFB_RUN}")
      add_dependencies(${test_name} facet_viewer)
      set_tests_properties(${test_name} PROPERTIES LABELS viewer TIMEOUT 120)
    endif()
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

  # The C API (include/facet/facet.h): its example, a C program that links the core only
  # (tests/test_capi.cpp compares its image with the C++ API's), and the header compiled
  # as strict C99 on its own.
  enable_language(C)
  add_executable(facet_c_example examples/c/render_spheres.c)
  set_target_properties(facet_c_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                        LINKER_LANGUAGE CXX)
  target_compile_options(facet_c_example PRIVATE -pedantic -Wall -Wextra -Werror)
  target_link_libraries(facet_c_example PRIVATE facet m)
  add_test(NAME test_capi_header_c99
           COMMAND ${CMAKE_C_COMPILER} -std=c99 -pedantic -Werror -Wall -Wextra -fsyntax-only
                   -I${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/tests/capi/header_c99.c)

  # The rasterization rules (fill, near plane, culling, depth, clearing) checked on the fast
  # path too, once per ISA (tests/test_reference_rules.cpp; 77 = the CPU lacks the ISA).
  # One per row built (FACET_ISAS), named as to_string(Isa) spells it.
  foreach(isa ${FACET_ISAS})
    string(REPLACE "sse4_2" "sse4.2" isa ${isa})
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
    file(READ ${fuzz_src} fuzz_text)
    if(NOT FACET_BUILD_IO AND fuzz_text MATCHES "facet/io\\.hpp")
      add_test(NAME test_fuzz_${fuzz_target} COMMAND ${CMAKE_COMMAND} -E echo "skipped: FACET_BUILD_IO=OFF")
      set_tests_properties(test_fuzz_${fuzz_target} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: ")
      continue()
    endif()
    add_executable(replay_${fuzz_target} ${fuzz_src} tests/fuzz/replay_main.cpp)
    facet_test_program(replay_${fuzz_target})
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
             COMMAND ${CMAKE_COMMAND} -E env NM=${CMAKE_NM} bash ${PROJECT_SOURCE_DIR}/tools/check_isa_symbols.sh
                     "$<TARGET_OBJECTS:facet>")
  endif()

  if(FACET_BUILD_TOOLS AND OSMESA_FOUND)
    target_compile_definitions(test_llvmpipe_peer PRIVATE FACET_PEER="$<TARGET_FILE:facet_llvmpipe_peer>")
    add_dependencies(test_llvmpipe_peer facet_llvmpipe_peer)
  endif()

  # A build without oneTBB, or without threads, has nothing of them to link (FACET_TASKING).
  if(NOT FACET_TASKING STREQUAL "onetbb")
    add_test(NAME test_tasking_symbols
             COMMAND ${CMAKE_COMMAND} -E env NM=${CMAKE_NM} bash ${PROJECT_SOURCE_DIR}/tools/check_tasking_symbols.sh
                     ${FACET_TASKING} $<TARGET_FILE:facet> $<TARGET_FILE:facet_reference>)
  endif()

  # Every status-returning call of the public headers warns when its Status is dropped.
  add_test(NAME test_nodiscard
           COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DSOURCE=${PROJECT_SOURCE_DIR}/tests/api/discarded_status.cpp
                   -DINCLUDE=${PROJECT_SOURCE_DIR}/include -P ${PROJECT_SOURCE_DIR}/tests/api/check_nodiscard.cmake)

  include(tests/package/package_tests.cmake)

  # `ctest -j` on a fresh build has no timing history and starts tests in the order above;
  # the longest (a minute or more in Release, several under sanitizers) are started first,
  # so that none is left running alone at the end while the other cores idle.
  set(cost 100)
  foreach(test test_exactly_once test_fast_determinism test_package_subdirectory test_differential test_cli
               test_fast_allocations test_depth_continuity test_golden test_fast_accuracy test_llvmpipe_peer)
    if(TEST ${test})
      set_tests_properties(${test} PROPERTIES COST ${cost})
      math(EXPR cost "${cost} - 5")
    endif()
  endforeach()
endif()

# --- fuzz targets: tests/fuzz/fuzz_*.cpp, libFuzzer programs run by tools/fuzz.sh --------
if(FACET_BUILD_FUZZERS)
  file(GLOB FACET_FUZZ_SOURCES CONFIGURE_DEPENDS tests/fuzz/fuzz_*.cpp)
  foreach(fuzz_src ${FACET_FUZZ_SOURCES})
    get_filename_component(fuzz_name ${fuzz_src} NAME_WE)
    add_executable(${fuzz_name} ${fuzz_src})
    facet_test_program(${fuzz_name})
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
    target_link_libraries(${bench_name} PRIVATE facet facet_reference benchmark::benchmark ${FACET_TBB} xsimd glm::glm)
  endforeach()
endif()

# --- install: the libraries, their headers and the CMake package facet ----------------
if(FACET_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(FACET_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/facet)
  install(TARGETS ${FACET_INSTALLED_TARGETS} EXPORT facetTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT facet_development
          FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT facet_development)
  install(EXPORT facetTargets NAMESPACE facet:: DESTINATION ${FACET_CMAKE_DIR} COMPONENT facet_development)
  configure_package_config_file(cmake/facetConfig.cmake.in ${PROJECT_BINARY_DIR}/facetConfig.cmake
                                INSTALL_DESTINATION ${FACET_CMAKE_DIR})
  # 0.x: a new minor version may change the API.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/facetConfigVersion.cmake COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/facetConfig.cmake ${PROJECT_BINARY_DIR}/facetConfigVersion.cmake
          DESTINATION ${FACET_CMAKE_DIR} COMPONENT facet_development)
  # pkg-config, for builds without CMake: the core only (facet.pc).
  file(RELATIVE_PATH FACET_PC_PREFIX_FROM_PCFILEDIR /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  # What a static link of the core needs besides it (FACET_TASKING).
  set(FACET_PC_REQUIRES_PRIVATE "")
  set(FACET_PC_LIBS_PRIVATE "")
  if(FACET_TASKING STREQUAL "onetbb")
    set(FACET_PC_REQUIRES_PRIVATE "Requires.private: tbb")
  elseif(FACET_TASKING STREQUAL "std_threads")
    set(FACET_PC_LIBS_PRIVATE "Libs.private: -pthread")
  endif()
  configure_file(cmake/facet.pc.in ${PROJECT_BINARY_DIR}/facet.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/facet.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
          COMPONENT facet_development)
  if(FACET_BUILD_TOOLS)
    install(TARGETS facet_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT facet_runtime)
  endif()
endif()
