# fetire's instances library: the heavy templates (the element's evaluation, the tire's
# assembly with each contact law, the rig's tests) explicitly instantiated once, for the
# project's own tests, tools, examples and benchmarks. They link it and see
# FETIRE_EXTERN_TEMPLATES, under which the headers declare those instantiations extern, so
# that no other translation unit compiles them again. Not installed: a program that embeds
# fetire header-only instantiates what it uses (docs/architecture.md, "Build time").
file(GLOB instance_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Static, so that a program takes only the objects it uses.
add_library(fetire_instances STATIC ${instance_sources})
target_link_libraries(fetire_instances PUBLIC fetire::fetire)
target_compile_definitions(fetire_instances PUBLIC FETIRE_EXTERN_TEMPLATES)
target_compile_options(fetire_instances PRIVATE -Wall -Wextra -Wpedantic)
