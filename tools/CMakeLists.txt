# The fetire command-line program (CLI11): one binary, one subcommand per job. fetire.cpp
# parses the options; every subcommand's work is its own translation unit
# (tools/fetire_<name>.cpp), so that they compile in parallel and the parser compiles no
# element code.
add_executable(fetire_cli fetire.cpp fetire_info.cpp fetire_shell.cpp fetire_bounce.cpp fetire_rig.cpp fetire_massless.cpp
                          fetire_fit.cpp)
set_target_properties(fetire_cli PROPERTIES OUTPUT_NAME fetire)
target_link_libraries(fetire_cli PRIVATE fetire::fetire fetire_instances)
target_compile_options(fetire_cli PRIVATE -Wall -Wextra -Wpedantic)
# Where `fetire bounce`, `fetire rig` and `fetire fit` find plot-bounce.py, plot-rig.py and
# plot-fit.py (the source tree: scripts are not installed).
target_compile_definitions(fetire_cli PRIVATE FETIRE_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
install(TARGETS fetire_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
