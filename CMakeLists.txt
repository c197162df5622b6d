cmake_minimum_required(VERSION 3.22)
project(fetire VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 finite-element tire dynamics")

option(FETIRE_BUILD_TESTS    "Build the Catch2 test suite"        ON)
option(FETIRE_BUILD_TOOLS    "Build the fetire command-line tool" ON)
option(FETIRE_BUILD_EXAMPLES "Build the examples"                 ON)
option(FETIRE_BUILD_BENCH    "Build the benchmarks"               ON)
# fetire's own programs are built for the processor of the building machine (AVX2 and FMA
# where it has them: the element's tangents and the dual-number Jacobians run 1.3 to 2.6
# times faster, docs/benchmarks.md). OFF for binaries that must run on any x86-64. The
# library target does not carry the flag: a program that embeds fetire chooses its own.
# AVX-512 is left out: with it g++ 12 prints hundreds of false "may be used uninitialized"
# warnings from its own intrinsics inlined into Eigen, and it gained under 4 % on the element.
option(FETIRE_NATIVE_ARCH    "Compile the tests, tools, examples and benchmarks with -march=native" ON)

include(GNUInstallDirs)
include(cmake/fetireDependencies.cmake)   # the same lookups as the installed fetireConfig.cmake

# ---- the library: one INTERFACE target ---------------------------------------------
add_library(fetire INTERFACE)
add_library(fetire::fetire ALIAS fetire)
target_compile_features(fetire INTERFACE cxx_std_20)
target_include_directories(fetire INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
fetire_link_dependencies(fetire)

# ---- install: headers, target export, fetireConfig.cmake ----------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/fetire DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS fetire EXPORT fetireTargets)
set(FETIRE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fetire)
install(EXPORT fetireTargets NAMESPACE fetire:: DESTINATION ${FETIRE_CMAKE_DIR})
configure_package_config_file(cmake/fetireConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fetireConfig.cmake INSTALL_DESTINATION ${FETIRE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fetireConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fetireConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/fetireConfigVersion.cmake
              cmake/fetireDependencies.cmake
        DESTINATION ${FETIRE_CMAKE_DIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fetire)

# ---- programs -------------------------------------------------------------------------
if(FETIRE_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native FETIRE_COMPILER_HAS_MARCH_NATIVE)
  check_cxx_compiler_flag(-mno-avx512f FETIRE_COMPILER_HAS_NO_AVX512)
  if(FETIRE_COMPILER_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    if(FETIRE_COMPILER_HAS_NO_AVX512)
      add_compile_options(-mno-avx512f)
    endif()
  else()
    message(STATUS "fetire: the compiler does not take -march=native; programs are built for the generic target")
  endif()
endif()
# The heavy templates compiled once for the programs below (instances/, docs/architecture.md).
if(FETIRE_BUILD_TOOLS OR FETIRE_BUILD_TESTS OR FETIRE_BUILD_EXAMPLES OR FETIRE_BUILD_BENCH)
  add_subdirectory(instances)
endif()
if(FETIRE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(FETIRE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FETIRE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FETIRE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
