# tests/interop: a second DDS vendor on bioforage's topics. fastdds_peer is a Fast DDS
# 2.9 program whose types fastddsgen generates from idl/bioforage.idl at build time, unchanged;
# interop_test runs it against real runs on loopback (label integration). Where fastddsgen, Java
# or Fast DDS is missing (scripts/deps interop installs them), the test is reported skipped, not passed.
find_program(BIOFORAGE_FASTDDSGEN fastddsgen)
find_program(BIOFORAGE_JAVA java)
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
set(_missing "")
if(NOT BIOFORAGE_FASTDDSGEN)
  list(APPEND _missing fastddsgen)
endif()
if(NOT BIOFORAGE_JAVA)
  list(APPEND _missing java)
endif()
if(NOT fastrtps_FOUND)
  list(APPEND _missing "Fast DDS (fastrtps)")
endif()
if(NOT fastcdr_FOUND)
  list(APPEND _missing fastcdr)
endif()
if(_missing)
  list(JOIN _missing ", " _missing)
  set(_why "interop: SKIPPED: ${_missing} not found (scripts/deps interop installs \
fastddsgen default-jre-headless libfastrtps-dev)")
  message(STATUS "${_why}")
  add_test(NAME interop_skipped COMMAND sh -c "echo \"$0\"; exit 77" "${_why}")
  set_tests_properties(interop_skipped PROPERTIES LABELS integration SKIP_RETURN_CODE 77)
  return()
endif()

set(_gen ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(_gen_files ${_gen}/bioforage.cxx ${_gen}/bioforage.h ${_gen}/bioforagePubSubTypes.cxx
               ${_gen}/bioforagePubSubTypes.h)
add_custom_command(
  OUTPUT ${_gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND ${BIOFORAGE_FASTDDSGEN} -replace -d ${_gen} ${PROJECT_SOURCE_DIR}/idl/bioforage.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/bioforage.idl
  COMMENT "fastddsgen: Fast DDS types from idl/bioforage.idl"
  VERBATIM)

add_executable(fastdds_peer fastdds_peer.cc ${_gen}/bioforage.cxx ${_gen}/bioforagePubSubTypes.cxx)
target_include_directories(fastdds_peer PRIVATE ${_gen})
target_link_libraries(fastdds_peer PRIVATE fastrtps fastcdr bioforage_process)
set_source_files_properties(fastdds_peer.cc PROPERTIES COMPILE_OPTIONS "${BIOFORAGE_WARNINGS}")

add_executable(interop_test interop_test.cc)
target_link_libraries(interop_test PRIVATE bioforage_core bioforage_test_util GTest::gtest
                      GTest::gtest_main)
target_compile_options(interop_test PRIVATE ${BIOFORAGE_WARNINGS})
target_compile_definitions(interop_test PRIVATE
    BIOFORAGE_FASTDDS_PEER="$<TARGET_FILE:fastdds_peer>"
    BIOFORAGE_FASTDDS_PROFILE="${CMAKE_CURRENT_SOURCE_DIR}/fastdds_loopback.xml")
add_dependencies(interop_test fastdds_peer world agent supervisor bioforage)
gtest_discover_tests(interop_test TEST_PREFIX interop_ PROPERTIES LABELS integration TIMEOUT 300
                     DISCOVERY_TIMEOUT 60)
