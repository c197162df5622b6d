# Benchmarks print figures (time per evaluation, iterations, DOF); they never fail on time.
foreach(name bench_element bench_tire bench_contact)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fetire::fetire fetire_instances)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  target_compile_definitions(${name} PRIVATE FETIRE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
