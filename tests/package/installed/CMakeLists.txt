# A consumer of the installed package (tests/package/package_tests.cmake).
cmake_minimum_required(VERSION 3.25)
project(facet_installed_consumer LANGUAGES CXX)
find_package(facet 0.1 REQUIRED COMPONENTS reference io)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE facet::facet facet::reference facet::io)
