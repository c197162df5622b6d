# The fetire command-line program (CLI11): one binary, one subcommand per job. Subcommands
# that instantiate the tire system (fetire_bounce.cpp, fetire_rig.cpp) have their own
# translation units, so that they compile in parallel with the rest.
add_executable(fetire_cli fetire.cpp fetire_bounce.cpp fetire_rig.cpp fetire_massless.cpp fetire_fit.cpp)
set_target_properties(fetire_cli PROPERTIES OUTPUT_NAME fetire)
target_link_libraries(fetire_cli PRIVATE fetire::fetire fetire_instances)
target_compile_options(fetire_cli PRIVATE -Wall -Wextra -Wpedantic)
# Where `fetire bounce`, `fetire rig` and `fetire fit` find plot-bounce.py, plot-rig.py and
# plot-fit.py (the source tree: scripts are not installed).
target_compile_definitions(fetire_cli PRIVATE FETIRE_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
install(TARGETS fetire_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
