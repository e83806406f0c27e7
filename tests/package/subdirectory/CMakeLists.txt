# A parent project that takes facet's source tree with add_subdirectory and every facet
# option at its default (tests/package/package_tests.cmake): it must get the core alone.
cmake_minimum_required(VERSION 3.25)
project(facet_subdirectory_consumer LANGUAGES CXX)
if(NOT FACET_SOURCE_DIR)
  message(FATAL_ERROR "configure with -DFACET_SOURCE_DIR=<facet's source tree>")
endif()
add_subdirectory(${FACET_SOURCE_DIR} facet)

if(CMAKE_BUILD_TYPE)
  message(FATAL_ERROR "facet set the parent's CMAKE_BUILD_TYPE to '${CMAKE_BUILD_TYPE}'")
endif()
foreach(target facet_reference facet_io facet_cli facet_test_main test_golden bench_frame)
  if(TARGET ${target})
    message(FATAL_ERROR "facet built ${target} under add_subdirectory; only the core library is expected")
  endif()
endforeach()
if(NOT TARGET facet::facet)
  message(FATAL_ERROR "facet did not define facet::facet")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE facet::facet)
