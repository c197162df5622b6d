# One test program per folder of include/fetire (tests mirror the tree); each test file
# includes the header it tests first, so every header is checked to compile alone.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(fetire_catch_main OBJECT catch_main.cpp)
target_link_libraries(fetire_catch_main PUBLIC Catch2::Catch2)

# Directory of bundled data and of test fixtures, seen by the tests as macros.
set(FETIRE_TEST_DEFINITIONS
  FETIRE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  FETIRE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  FETIRE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)

foreach(group core material mesh io road element shell tire solve integrate contact rig massless)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${group}/*.cpp)
  if(sources)
    add_executable(test_${group} ${sources} $<TARGET_OBJECTS:fetire_catch_main>)
    target_link_libraries(test_${group} PRIVATE fetire::fetire Catch2::Catch2)
    target_compile_definitions(test_${group} PRIVATE ${FETIRE_TEST_DEFINITIONS})
    target_compile_options(test_${group} PRIVATE -Wall -Wextra -Wpedantic)
    # --warn NoTests: a test whose name ctest mangles (a ";" splits it into two) matches no test case
    # and must fail, not pass in no time.
    catch_discover_tests(test_${group} TEST_PREFIX "${group}: " EXTRA_ARGS --warn NoTests)
  endif()
endforeach()

# The shell tests run the built command-line program (fetire shell) on problem files they write.
# The program is a link-time dependency, not add_dependencies(): that would hold back the
# compilation of test_shell's objects until fetire_cli is built (minutes, on two cores).
if(TARGET fetire_cli AND TARGET test_shell)
  target_compile_definitions(test_shell PRIVATE FETIRE_CLI="$<TARGET_FILE:fetire_cli>")
  set_property(TARGET test_shell APPEND PROPERTY LINK_DEPENDS $<TARGET_FILE:fetire_cli>)
endif()

add_subdirectory(install)

# fetire bounce run as a user would: a 0.1 m drop on a coarse mesh (one impact, a few
# seconds) with its JSON, CSV and PNG checked, and bad options refused with exit status 1.
find_package(Python3 COMPONENTS Interpreter)

# No test name may hold ';' (ctest splits the name in two and both halves fail) or '[' ']'
# (Catch2 reads them as tags): checked over the sources, before any test program runs.
if(Python3_Interpreter_FOUND)
  add_test(NAME "tests: no test name holds a semicolon or a square bracket"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_test_names.py
                   ${CMAKE_CURRENT_SOURCE_DIR})
endif()
if(TARGET fetire_cli AND Python3_Interpreter_FOUND)
  set(check_bounce ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_bounce.py)
  add_test(NAME "tools: fetire bounce writes the result JSON, the history CSV and the plot"
           COMMAND ${check_bounce} run $<TARGET_FILE:fetire_cli> ${PROJECT_SOURCE_DIR}/data/tires/195_70R15.json
                   ${CMAKE_CURRENT_BINARY_DIR}/output/bounce_cli.json)
  add_test(NAME "tools: fetire bounce refuses a bad height, a bad time and a missing tire file"
           COMMAND ${check_bounce} bad-options $<TARGET_FILE:fetire_cli> ${PROJECT_SOURCE_DIR}/data/tires/195_70R15.json)
  set_tests_properties("tools: fetire bounce writes the result JSON, the history CSV and the plot"
                       PROPERTIES TIMEOUT 120)

  # fetire rig run as a user would, on the quick series of tests/tools/check_rig.py (a coarse
  # mesh, loads 2 and 3 kN, two levels per curve; about 25 s on 2 cores): rig.json, the CSVs,
  # the plots and a ParaView series checked; a SIGINT after the first load and --resume giving
  # the numbers of an uninterrupted run; bad options refused with exit status 1.
  set(check_rig ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_rig.py)
  set(rig_tire ${PROJECT_SOURCE_DIR}/data/tires/195_70R15.json)
  add_test(NAME "tools: fetire rig writes rig.json, the CSV tables, the plots and a ParaView series"
           COMMAND ${check_rig} run $<TARGET_FILE:fetire_cli> ${rig_tire} ${CMAKE_CURRENT_BINARY_DIR}/output/rig_cli)
  add_test(NAME "tools: fetire rig stops on SIGINT after a load and --resume gives the uninterrupted result"
           COMMAND ${check_rig} resume $<TARGET_FILE:fetire_cli> ${rig_tire}
                   ${CMAKE_CURRENT_BINARY_DIR}/output/rig_cli_resume)
  add_test(NAME "tools: fetire rig refuses bad loads, slips, ParaView requests, a missing tire and a bad resume"
           COMMAND ${check_rig} bad-options $<TARGET_FILE:fetire_cli> ${rig_tire})
  set_tests_properties("tools: fetire rig writes rig.json, the CSV tables, the plots and a ParaView series"
                       PROPERTIES TIMEOUT 180)
  set_tests_properties("tools: fetire rig stops on SIGINT after a load and --resume gives the uninterrupted result"
                       PROPERTIES TIMEOUT 300)
  set_tests_properties("tools: fetire rig refuses bad loads, slips, ParaView requests, a missing tire and a bad resume"
                       PROPERTIES TIMEOUT 180)

  # fetire massless on hand-written TMEasy and tabular model files: forces against the
  # published formulas computed in Python, bad options refused with exit status 1 (1 s each).
  set(check_massless ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_massless.py)
  add_test(NAME "tools: fetire massless prints TMEasy and tabular forces that match the published formulas"
           COMMAND ${check_massless} run $<TARGET_FILE:fetire_cli>)
  add_test(NAME "tools: fetire massless refuses a bad load, slip angle, camber and model file"
           COMMAND ${check_massless} bad-options $<TARGET_FILE:fetire_cli>)

  # fetire fit on the bundled rig result (3 loads; about 5 s): the tabular file returns the rig's
  # points, the TMEasy file its reported residuals, Kz is the secant at the rated load, the plots;
  # a fit stopped by --max-iterations exits 2 with its files; bad options exit 1.
  set(check_fit ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_fit.py)
  set(fit_rig ${PROJECT_SOURCE_DIR}/data/rig-results/195_70R15.json)
  add_test(NAME "tools: fetire fit writes the tabular and TMEasy model files, the report, the curves and the plots"
           COMMAND ${check_fit} run $<TARGET_FILE:fetire_cli> ${fit_rig} ${CMAKE_CURRENT_BINARY_DIR}/output/fit_cli)
  add_test(NAME "tools: fetire fit refuses a rated load outside the tested loads, a bad nMz, a rig file without curves and a missing file"
           COMMAND ${check_fit} bad-options $<TARGET_FILE:fetire_cli> ${fit_rig})
  set_tests_properties("tools: fetire fit writes the tabular and TMEasy model files, the report, the curves and the plots"
                       PROPERTIES TIMEOUT 120)
endif()
