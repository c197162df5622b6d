# fetire's examples: complete programs, one executable per examples/NN-name.cpp, each run
# by ctest with its quick option. Built inside fetire's tree (FETIRE_BUILD_EXAMPLES) or out
# of tree against an installed fetire:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/fetire && cmake --build build-examples
cmake_minimum_required(VERSION 3.22)
if(NOT TARGET fetire::fetire)
  project(fetire_examples LANGUAGES CXX)
  find_package(fetire REQUIRED)
endif()
enable_testing()

file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]-*.cpp)
foreach(source ${example_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(example-${name} ${source})
  set_target_properties(example-${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(example-${name} PRIVATE fetire::fetire)
  if(TARGET fetire_instances)  # inside fetire's tree: the templates compiled once (instances/)
    target_link_libraries(example-${name} PRIVATE fetire_instances)
  endif()
  target_compile_options(example-${name} PRIVATE -Wall -Wextra -Wpedantic)
  # The bundled tire, roads and rig result, beside this directory in fetire's source tree.
  target_compile_definitions(example-${name} PRIVATE FETIRE_EXAMPLE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
  add_test(NAME "example: ${name}" COMMAND example-${name} --quick)
  set_tests_properties("example: ${name}" PROPERTIES LABELS "example")
endforeach()
