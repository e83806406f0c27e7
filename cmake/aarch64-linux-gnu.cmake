# Cross build for AArch64 Linux with Debian's cross compiler (g++-aarch64-linux-gnu), tests
# run under qemu-user (qemu-user): the NEON row (FACET_ISAS scalar;neon) on an x86-64 host.
#   cmake -S . -B build-neon -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake \
#         -DFACET_TASKING=std_threads -DFACET_BUILD_IO=OFF -DFACET_BUILD_TOOLS=OFF ...
#   ctest --test-dir build-neon      # each test program runs as qemu-aarch64 -L <sysroot> test
# oneTBB, tinyobjloader, PNG and CLI11's programs are not built (Debian has no arm64 libraries
# installed on the host; .ci/run's NEON stage says what it builds). The header-only
# dependencies (xsimd, xtl, GLM, doctest) are the host's: their headers hold no host code.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(FACET_AARCH64_SYSROOT /usr/aarch64-linux-gnu)
# -L: where qemu finds the target's dynamic loader and libraries (libstdc++, libc).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L ${FACET_AARCH64_SYSROOT})

# Libraries and programs from the target's tree only; packages from both, for the host's
# header-only ones. xsimd's package sits in the host's multiarch folder, which a search for
# aarch64 does not look in.
set(CMAKE_FIND_ROOT_PATH ${FACET_AARCH64_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
if(NOT DEFINED xsimd_DIR AND EXISTS /usr/lib/x86_64-linux-gnu/cmake/xsimd/xsimdConfig.cmake)
  set(xsimd_DIR /usr/lib/x86_64-linux-gnu/cmake/xsimd CACHE PATH "xsimd's (header-only) CMake package, the host's")
endif()
