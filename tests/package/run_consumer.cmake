# Builds and runs one consumer project of tests/package (package_tests.cmake says which).
# cmake -DMODE=installed|subdirectory -DFACET_SOURCE_DIR=... -DFACET_BUILD_DIR=...
#       -DWORK_DIR=... -DCXX=... -DGENERATOR=... -P run_consumer.cmake
cmake_minimum_required(VERSION 3.25)
foreach(var MODE FACET_SOURCE_DIR FACET_BUILD_DIR WORK_DIR CXX GENERATOR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is missing")
  endif()
endforeach()

function(run what)
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  string(TIMESTAMP t1 "%s")
  math(EXPR seconds "${t1} - ${t0}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n  ${ARGN}\n${out}")
  endif()
  message(STATUS "${what}: ok (${seconds} s)")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(consumer ${FACET_SOURCE_DIR}/tests/package/${MODE})
if(MODE STREQUAL "installed")
  set(prefix ${WORK_DIR}/prefix)
  run("install" ${CMAKE_COMMAND} --install ${FACET_BUILD_DIR} --prefix ${prefix} --component facet_development)
  # The package holds the public headers and nothing of lib/.
  foreach(file include/facet/facet.hpp include/facet/builtin_scenes.hpp include/facet/io.hpp
               lib/cmake/facet/facetConfig.cmake lib/cmake/facet/facetConfigVersion.cmake lib/pkgconfig/facet.pc)
    if(NOT EXISTS ${prefix}/${file})
      message(FATAL_ERROR "the installed package lacks ${file}")
    endif()
  endforeach()
  file(GLOB_RECURSE private_headers ${prefix}/include/*/worker_pool.hpp ${prefix}/include/base/*)
  if(private_headers)
    message(FATAL_ERROR "the installed package holds private headers: ${private_headers}")
  endif()
  # pkg-config: the core-only program of the subdirectory consumer, compiled and linked
  # with nothing but what facet.pc says.
  find_program(PKG_CONFIG pkg-config REQUIRED)
  set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
  execute_process(COMMAND ${PKG_CONFIG} --static --cflags --libs facet RESULT_VARIABLE rc OUTPUT_VARIABLE flags
                  ERROR_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --static --cflags --libs facet failed: ${flags}")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  file(MAKE_DIRECTORY ${WORK_DIR}/pkg-config)
  run("pkg-config build" ${CXX} -std=c++20 ${FACET_SOURCE_DIR}/tests/package/subdirectory/main.cpp
      -o ${WORK_DIR}/pkg-config/square ${flags})
  run("pkg-config run" ${WORK_DIR}/pkg-config/square)
  run("configure" ${CMAKE_COMMAND} -S ${consumer} -B ${WORK_DIR}/build -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
elseif(MODE STREQUAL "subdirectory")
  # Everything but the core's dependencies made unfindable: a find_package of any of them
  # fails, and facet's configure with it.
  set(disabled)
  foreach(pkg glm nlohmann_json CLI11 doctest benchmark PkgConfig)
    list(APPEND disabled -DCMAKE_DISABLE_FIND_PACKAGE_${pkg}=ON)
  endforeach()
  # No CMAKE_BUILD_TYPE: the consumer checks that facet leaves it unset (and builds at -O0,
  # which is quicker to compile).
  run("configure" ${CMAKE_COMMAND} -S ${consumer} -B ${WORK_DIR}/build -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX}
      -DFACET_SOURCE_DIR=${FACET_SOURCE_DIR} ${disabled})
else()
  message(FATAL_ERROR "run_consumer.cmake: MODE must be installed or subdirectory, got '${MODE}'")
endif()
run("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("run" ${WORK_DIR}/build/consumer ${WORK_DIR})
message(STATUS "consumer says: ${last_output}")
