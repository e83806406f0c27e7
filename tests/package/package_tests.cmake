# facet as an embedder consumes it (README.md, "Embedding the library"): ctest -L package.
#   test_package_installed     installs this build's libraries, headers, CMake package and
#                              facet.pc into a temporary prefix, builds and runs a core-only
#                              program with the flags of `pkg-config --static facet`, then a
#                              consumer that calls find_package(facet COMPONENTS reference io);
#   test_package_subdirectory  builds and runs a consumer that add_subdirectory()s the
#                              source tree with every option at its default: the core only,
#                              with the other dependencies' find_package disabled, so a
#                              core-only parent provably needs just xsimd and oneTBB.
# Skipped in sanitizer and fuzzer builds, whose objects need the sanitizer runtime that a
# plain consumer does not link.
set(facet_package_tests test_package_installed test_package_subdirectory)
if(FACET_SANITIZE OR FACET_BUILD_FUZZERS OR NOT FACET_INSTALL)
  foreach(test ${facet_package_tests})
    add_test(NAME ${test} COMMAND ${CMAKE_COMMAND} -E echo "skipped: sanitizer, fuzzer or FACET_INSTALL=OFF build")
    set_tests_properties(${test} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: " LABELS package)
  endforeach()
  return()
endif()
foreach(mode installed subdirectory)
  add_test(NAME test_package_${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DFACET_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DFACET_BUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/package_tests/${mode}
                   -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${PROJECT_SOURCE_DIR}/tests/package/run_consumer.cmake)
  set_tests_properties(test_package_${mode} PROPERTIES LABELS package TIMEOUT 600)
endforeach()
