cmake_minimum_required(VERSION 3.22)
project(bioforage VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Every dependency comes from Debian bookworm packages (see scripts/deps).
find_package(CycloneDDS REQUIRED)
include(${CycloneDDS_DIR}/idlc/Generate.cmake OPTIONAL RESULT_VARIABLE _idlc_generate)
find_package(Bullet REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)
find_package(Protobuf REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

set(BIOFORAGE_WARNINGS -Wall -Wextra)

# --- DDS types, generated from idl/ with Cyclone's idlc (C) -------------------------------
idlc_generate(TARGET bioforage_idl FILES ${CMAKE_SOURCE_DIR}/idl/bioforage.idl
              DEFAULT_EXTENSIBILITY final)
# Generated C is included from C++ as <bioforage.h>. The generated sources are compiled once, into
# bioforage_common, rather than into every target that links bioforage_idl.
get_target_property(BIOFORAGE_IDL_SOURCES bioforage_idl INTERFACE_SOURCES)
get_target_property(BIOFORAGE_IDL_INCLUDES bioforage_idl INTERFACE_INCLUDE_DIRECTORIES)

# --- Config and record schemas, generated from .proto with protoc --------------------------
set(PROTO_FILES
    ${CMAKE_SOURCE_DIR}/bioforage/proto/config.proto
    ${CMAKE_SOURCE_DIR}/bioforage/proto/record.proto
    ${CMAKE_SOURCE_DIR}/bioforage/proto/campaign.proto)
set(PROTO_SRCS)
set(PROTO_HDRS)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/gen/bioforage/proto)
foreach(_proto ${PROTO_FILES})
  get_filename_component(_name ${_proto} NAME_WE)
  set(_cc ${CMAKE_BINARY_DIR}/gen/bioforage/proto/${_name}.pb.cc)
  set(_h ${CMAKE_BINARY_DIR}/gen/bioforage/proto/${_name}.pb.h)
  add_custom_command(
    OUTPUT ${_cc} ${_h}
    COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR}/gen -I${CMAKE_SOURCE_DIR} ${_proto}
    DEPENDS ${_proto} protobuf::protoc
    COMMENT "protoc ${_name}.proto")
  list(APPEND PROTO_SRCS ${_cc})
  list(APPEND PROTO_HDRS ${_h})
endforeach()
add_library(bioforage_proto STATIC ${PROTO_SRCS})
target_include_directories(bioforage_proto PUBLIC ${CMAKE_BINARY_DIR}/gen)
target_link_libraries(bioforage_proto PUBLIC protobuf::libprotobuf)
set_target_properties(bioforage_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- The embedded default experiment -------------------------------------------------------
set(DEFAULT_CONFIG ${CMAKE_SOURCE_DIR}/configs/default.textproto)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEFAULT_CONFIG})
file(READ ${DEFAULT_CONFIG} BIOFORAGE_DEFAULT_CONFIG_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/cyclonedds.xml)
file(READ ${CMAKE_SOURCE_DIR}/configs/cyclonedds.xml BIOFORAGE_DDS_XML_TEXT)
configure_file(${CMAKE_SOURCE_DIR}/bioforage/default_config.cc.in
               ${CMAKE_BINARY_DIR}/gen/bioforage/default_config.cc @ONLY)

# --- Shared library: config, colours, DDS wrappers, lockstep, record, metrics ---------------
file(GLOB COMMON_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bioforage/*.cc)
add_library(bioforage_common STATIC ${COMMON_SRCS} ${CMAKE_BINARY_DIR}/gen/bioforage/default_config.cc)
target_include_directories(bioforage_common PUBLIC ${CMAKE_SOURCE_DIR})
target_sources(bioforage_common PRIVATE ${BIOFORAGE_IDL_SOURCES})
target_include_directories(bioforage_common PUBLIC ${BIOFORAGE_IDL_INCLUDES})
target_link_libraries(bioforage_common PUBLIC bioforage_proto CycloneDDS::ddsc
                      Threads::Threads)
target_compile_options(bioforage_common PRIVATE ${BIOFORAGE_WARNINGS})

# --- World: Bullet physics and sensor rendering (pure logic, no DDS) ------------------------
file(GLOB WORLD_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/world/*.cc)
list(FILTER WORLD_SRCS EXCLUDE REGEX ".*/main\\.cc$")
add_library(world_core STATIC ${WORLD_SRCS})
target_include_directories(world_core PUBLIC ${CMAKE_SOURCE_DIR} ${BULLET_INCLUDE_DIRS})
target_link_libraries(world_core PUBLIC bioforage_common ${BULLET_LIBRARIES} ${OpenCV_LIBS}
                      Eigen3::Eigen)
target_compile_options(world_core PRIVATE ${BIOFORAGE_WARNINGS})

# --- Agent: perception, spiking network, threshold adaptation (pure logic, no DDS) ----------
file(GLOB AGENT_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/agent/*.cc)
list(FILTER AGENT_SRCS EXCLUDE REGEX ".*/main\\.cc$")
add_library(agent_core STATIC ${AGENT_SRCS})
target_include_directories(agent_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(agent_core PUBLIC bioforage_common ${OpenCV_LIBS} Eigen3::Eigen)
target_compile_options(agent_core PRIVATE ${BIOFORAGE_WARNINGS})

# --- Supervisor: activation sequence logic and metrics (pure logic, no DDS) -----------------
file(GLOB SUPERVISOR_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/supervisor/*.cc)
list(FILTER SUPERVISOR_SRCS EXCLUDE REGEX ".*/main\\.cc$")
add_library(supervisor_core STATIC ${SUPERVISOR_SRCS})
target_include_directories(supervisor_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(supervisor_core PUBLIC bioforage_common)
target_compile_options(supervisor_core PRIVATE ${BIOFORAGE_WARNINGS})

# --- Executables: thin DDS adapters ------------------------------------------------------
add_executable(world world/main.cc)
target_link_libraries(world PRIVATE world_core)
add_executable(agent agent/main.cc)
target_link_libraries(agent PRIVATE agent_core)
add_executable(supervisor supervisor/main.cc)
target_link_libraries(supervisor PRIVATE supervisor_core)
foreach(_exe world agent supervisor)
  target_compile_options(${_exe} PRIVATE ${BIOFORAGE_WARNINGS})
endforeach()

# The launcher and tools: bioforage run | record | render | campaign | report
file(GLOB CLI_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bioforage/cli/*.cc)
add_executable(bioforage ${CLI_SRCS})
target_link_libraries(bioforage PRIVATE world_core supervisor_core)
target_compile_options(bioforage PRIVATE ${BIOFORAGE_WARNINGS})
target_compile_definitions(bioforage PRIVATE
    BIOFORAGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Benchmarks print figures; they assert nothing.
file(GLOB BENCH_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/bench/*.cc)
foreach(_bench ${BENCH_SRCS})
  get_filename_component(_name ${_bench} NAME_WE)
  add_executable(${_name} ${_bench})
  if(_name MATCHES "^bench_world")
    target_link_libraries(${_name} PRIVATE world_core)
  elseif(_name MATCHES "^bench_agent")
    target_link_libraries(${_name} PRIVATE agent_core)
  else()
    target_link_libraries(${_name} PRIVATE world_core agent_core supervisor_core)
  endif()
  target_compile_options(${_name} PRIVATE ${BIOFORAGE_WARNINGS})
endforeach()

# --- Tests: one GoogleTest file per unit, plus multi-process integration tests --------------
enable_testing()
include(GoogleTest)
file(GLOB TEST_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cc)
add_library(bioforage_test_util STATIC ${CMAKE_SOURCE_DIR}/tests/test_util.cc)
target_include_directories(bioforage_test_util PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(bioforage_test_util PRIVATE
    BIOFORAGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    BIOFORAGE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
foreach(_test ${TEST_SRCS})
  get_filename_component(_name ${_test} NAME_WE)
  add_executable(${_name} ${_test})
  # A unit test links only the library of its unit (world_*, agent_*, supervisor_*, others the
  # shared library); integration tests link everything.
  if(_name MATCHES "^world_")
    set(_libs world_core)
  elseif(_name MATCHES "^agent_")
    set(_libs agent_core)
  elseif(_name MATCHES "^supervisor_")
    set(_libs supervisor_core)
  elseif(_name MATCHES "^integration_")
    set(_libs world_core agent_core supervisor_core)
  else()
    set(_libs bioforage_common)
  endif()
  target_link_libraries(${_name} PRIVATE ${_libs} bioforage_test_util GTest::gtest
                        GTest::gtest_main)
  target_compile_options(${_name} PRIVATE ${BIOFORAGE_WARNINGS})
  target_compile_definitions(${_name} PRIVATE
      BIOFORAGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      BIOFORAGE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  if(_name MATCHES "^integration_")
    add_dependencies(${_name} world agent supervisor bioforage)
    gtest_discover_tests(${_name} PROPERTIES LABELS integration TIMEOUT 900
                         DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${_name} PROPERTIES LABELS unit TIMEOUT 300 DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
