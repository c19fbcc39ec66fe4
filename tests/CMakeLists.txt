# Tests. unit/<layer>/*_test.cc: no fork, no DDS, no Python; each links only its layer.
# integration/*_test.cc: real processes over DDS on loopback (label integration).
include(GoogleTest)
find_package(GTest REQUIRED)  # found already by the top CMakeLists.txt

add_library(bioforage_test_util STATIC util/test_util.cc util/text_mutation.cc)
target_link_libraries(bioforage_test_util PUBLIC bioforage_process)
target_compile_definitions(bioforage_test_util PRIVATE
    BIOFORAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BIOFORAGE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
target_compile_options(bioforage_test_util PRIVATE ${BIOFORAGE_WARNINGS})

# bioforage_add_tests(GLOB LABEL TIMEOUT PREFIX LIBS...): one executable per file.
function(bioforage_add_tests glob label timeout prefix)
  file(GLOB _files CONFIGURE_DEPENDS ${glob})
  foreach(_file ${_files})
    get_filename_component(_stem ${_file} NAME_WE)
    set(_name ${prefix}${_stem})
    add_executable(${_name} ${_file})
    target_link_libraries(${_name} PRIVATE ${ARGN} bioforage_test_util GTest::gtest
                          GTest::gtest_main)
    target_compile_options(${_name} PRIVATE ${BIOFORAGE_WARNINGS})
    if(label STREQUAL "integration")
      add_dependencies(${_name} world agent supervisor bioforage)
    endif()
    # A test that needs a fixture (a ctest test that sets it up first) names it in
    # bioforage_fixtures_<executable>.
    set(_fixtures)
    if(DEFINED bioforage_fixtures_${_name})
      set(_fixtures FIXTURES_REQUIRED ${bioforage_fixtures_${_name}})
    endif()
    # Test names carry the executable: ctest -R agent_brain_test, or -R integration_run_test.
    gtest_discover_tests(${_name} TEST_PREFIX "${_name}." PROPERTIES LABELS ${label}
                         TIMEOUT ${timeout} ${_fixtures}
                         DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

bioforage_add_tests(unit/core/*_test.cc unit 120 "" bioforage_core)
bioforage_add_tests(unit/world/*_test.cc unit 120 "" bioforage_world)
bioforage_add_tests(unit/agent/*_test.cc unit 120 "" bioforage_agent)
bioforage_add_tests(unit/supervisor/*_test.cc unit 120 "" bioforage_supervisor)
bioforage_add_tests(unit/viz/*_test.cc unit 120 viz_ bioforage_viz bioforage_world bioforage_cli)
bioforage_add_tests(unit/app/*_test.cc unit 120 app_ bioforage_cli)
bioforage_add_tests(unit/process/*_test.cc unit 120 "" bioforage_process)
bioforage_add_tests(unit/transport/*_test.cc unit 120 transport_ bioforage_transport)
# The MCAP test reads run.mcap with an MCAP reader that is not ours: @mcap/core from the npm
# registry, under Node.js (scripts/deps test), installed into the build tree by its fixture.
set(bioforage_fixtures_integration_mcap_test mcap_reader)
bioforage_add_tests(integration/*_test.cc integration 600 integration_
                    bioforage_cli bioforage_world bioforage_agent bioforage_supervisor)
set(_npm ${PROJECT_BINARY_DIR}/npm)
add_test(NAME mcap_reader_install
         COMMAND npm install --prefer-offline --no-audit --no-fund --prefix ${_npm} @mcap/core@2.2.2)
set_tests_properties(mcap_reader_install PROPERTIES FIXTURES_SETUP mcap_reader
                     LABELS integration TIMEOUT 300)
target_compile_definitions(integration_mcap_test PRIVATE
    BIOFORAGE_MCAP_READER="${CMAKE_CURRENT_SOURCE_DIR}/integration/mcap_reader.mjs"
    BIOFORAGE_NPM_DIR="${_npm}")
add_subdirectory(interop)  # Fast DDS reads and writes our topics; skipped (said so) without it

# Benchmarks (tests/bench/) are added by the top CMakeLists.txt: they need no GoogleTest.

# The layering rule (see the top CMakeLists.txt): a unit test that reads the includes.
add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P
         ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)
set_tests_properties(layers PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME layers_selftest COMMAND ${CMAKE_COMMAND} -DLAYERS=${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake
         -DWORK=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_selftest.cmake)
set_tests_properties(layers_selftest PROPERTIES LABELS unit TIMEOUT 60)
# The example controller's program runs in a test with `bioforage run` giving it a robot.
add_dependencies(integration_controllers_test random_forager)
# The slow tests' costs, so that `ctest -j` starts them first even in a clean tree; read by ctest
# after the discovered tests' own files, hence after every bioforage_add_tests above.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_SOURCE_DIR}/test_costs.cmake)
