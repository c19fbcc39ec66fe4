cmake_minimum_required(VERSION 3.22)
project(bioforage VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Labour division in identical spiking bio-robots, distributed over DDS")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Release here is -O2 without debug info: the code RelWithDebInfo makes (the same results, bit
# for bit) at less build time (no -g: measured, see README "Quick start"); configure with
# -DCMAKE_BUILD_TYPE=RelWithDebInfo for a debugger.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
foreach(_lang C CXX)
  string(REPLACE "-O3" "-O2" CMAKE_${_lang}_FLAGS_RELEASE "${CMAKE_${_lang}_FLAGS_RELEASE}")
endforeach()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
option(BUILD_TESTING "Build the unit and integration tests" ON)
include(GNUInstallDirs)

# Every dependency comes from Debian bookworm packages (scripts/deps installs them).
find_package(CycloneDDS REQUIRED)
include(${CycloneDDS_DIR}/idlc/Generate.cmake OPTIONAL)
find_package(Bullet REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
# OpenCV: the runtime needs core, imgproc and imgcodecs (Debian libopencv-{core,imgproc,imgcodecs}-dev);
# videoio (`bioforage render` to a video) and highgui (`bioforage run --view`) are used when
# present (scripts/deps video). Debian ships OpenCV's CMake config only in libopencv-dev, which
# pulls every module and some 180 more packages, so without it the modules are found one by one.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs OPTIONAL_COMPONENTS videoio highgui)
if(NOT OpenCV_FOUND)
  find_path(BIOFORAGE_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  set(OpenCV_LIBS "")
  foreach(_module core imgproc imgcodecs videoio highgui)
    find_library(BIOFORAGE_OPENCV_${_module} opencv_${_module})
    if(BIOFORAGE_OPENCV_${_module} AND EXISTS ${BIOFORAGE_OPENCV_INCLUDE_DIR}/opencv2/${_module}.hpp)
      add_library(opencv_${_module} UNKNOWN IMPORTED)
      set_target_properties(opencv_${_module} PROPERTIES
          IMPORTED_LOCATION ${BIOFORAGE_OPENCV_${_module}}
          INTERFACE_INCLUDE_DIRECTORIES ${BIOFORAGE_OPENCV_INCLUDE_DIR})
      list(APPEND OpenCV_LIBS opencv_${_module})
    elseif(_module MATCHES "^(core|imgproc|imgcodecs)$")
      message(FATAL_ERROR "OpenCV ${_module} not found (scripts/deps installs libopencv-${_module}-dev)")
    endif()
  endforeach()
endif()
foreach(_module videoio highgui)
  string(TOUPPER ${_module} _upper)
  if(TARGET opencv_${_module})
    set(BIOFORAGE_HAVE_${_upper} ON)
  else()
    set(BIOFORAGE_HAVE_${_upper} OFF)
    message(STATUS "OpenCV ${_module} not found: ${_module} features are off (scripts/deps video)")
  endif()
endforeach()
find_package(Protobuf REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # bioforage certs, and the credential checks of --secure

# The interpreter `bioforage report` runs the campaign report's plotting script with (needs
# numpy and matplotlib, scripts/deps plots: Debian's /usr/bin/python3 has them, a bare pyenv
# build does not; one run's pictures are drawn in C++ and need no Python). Overridable at
# configure time (-DBIOFORAGE_PYTHON=...) and at run time (--python). Not found (the demo's
# packages have no Python), the default is /usr/bin/python3, where scripts/deps plots puts it.
find_program(BIOFORAGE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BIOFORAGE_PYTHON)
  find_program(BIOFORAGE_PYTHON NAMES python3)
endif()
set(BIOFORAGE_PYTHON ${BIOFORAGE_PYTHON} CACHE FILEPATH "Python 3 with numpy and matplotlib")
set(BIOFORAGE_PYTHON_DEFAULT ${BIOFORAGE_PYTHON})
if(NOT BIOFORAGE_PYTHON)
  set(BIOFORAGE_PYTHON_DEFAULT /usr/bin/python3)
endif()

set(BIOFORAGE_WARNINGS -Wall -Wextra)

# The tools' code (flags, child processes, campaigns, reports, the `bioforage` subcommands) runs
# once per command, not once per tick: in Release it is compiled at -O1, which takes about a
# quarter less compile time than -O2 (measured: app/cli/run.cc 9.5 s against 12.3 s of CPU) and
# changes no result (no floating-point reordering at either level). The steps, transport and
# the nodes stay at -O2. bioforage_tool_code(TARGET) marks a library or executable as such.
option(BIOFORAGE_TOOLS_O1 "Compile the tools' code at -O1 in Release" ON)
function(bioforage_tool_code target)
  if(BIOFORAGE_TOOLS_O1)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
endfunction()

# Precompiled headers: each library parses the heavy third-party headers its units include
# (spdlog, nlohmann-json, Protobuf, Bullet, OpenCV, Eigen) once, not once per unit. Each folder
# names its own list with bioforage_precompile(TARGET HEADER...); a target of one unit (the
# mains, the tests) gets none, its header would be compiled for one use.
option(BIOFORAGE_PCH "Precompiled headers for the heavy third-party headers" ON)
# ccache caches a unit built against a precompiled header only with -fpch-preprocess and these
# sloppiness settings (ccache's manual, "Precompiled headers"); without them it compiles every
# such unit again.
set(_pch_options "")
if(BIOFORAGE_PCH AND CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${CMAKE_CXX_COMPILER_LAUNCHER})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set(_pch_options $<$<COMPILE_LANGUAGE:CXX>:-fpch-preprocess>)
  endif()
endif()
function(bioforage_precompile target)
  if(NOT BIOFORAGE_PCH)
    return()
  endif()
  target_compile_options(${target} PRIVATE ${_pch_options})
  foreach(_header ${ARGN})  # C++ units only (transport also compiles idlc's C)
    string(REPLACE ">" "$<ANGLE-R>" _header "${_header}")
    target_precompile_headers(${target} PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:${_header}>")
  endforeach()
endfunction()
# Installed layout: data lives in PREFIX/share/bioforage, found relative to PREFIX/bin.
set(BIOFORAGE_DATA_RELDIR ${CMAKE_INSTALL_DATADIR}/bioforage)
file(RELATIVE_PATH BIOFORAGE_BIN_TO_DATA /${CMAKE_INSTALL_BINDIR} /${BIOFORAGE_DATA_RELDIR})

# The build tree mirrors the installed layout (bin/ beside share/bioforage/), so every tool finds
# its data the same way, relative to its own executable, in the build tree and once installed.
set(_share ${PROJECT_BINARY_DIR}/share/bioforage)
file(MAKE_DIRECTORY ${_share})
foreach(_item configs/arenas configs/bench configs/campaigns configs/default.textproto configs/cyclonedds.xml
        configs/paper_values.json idl scripts)
  get_filename_component(_name ${_item} NAME)
  if(NOT EXISTS ${_share}/${_name})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${_item} ${_share}/${_name} SYMBOLIC)
  endif()
endforeach()

# Layers, lowest first; each may use only those above it in this list (tests/unit/layers checks
# the includes): core (no DDS) -> transport (the only user of <dds/dds.h>) -> process (flags,
# children, signals) -> world | agent | supervisor (pure steps + node mains) -> viz -> app.
# The config, record and campaign schemas (core/proto/*.proto), included as
# "core/proto/NAME.pb.h". Generated here, at the top, because CMake 3.25's protobuf_generate
# names its outputs relative to the calling folder.
protobuf_generate(OUT_VAR BIOFORAGE_PROTO_SRCS LANGUAGE cpp
                  PROTOS ${PROJECT_SOURCE_DIR}/core/proto/config.proto
                         ${PROJECT_SOURCE_DIR}/core/proto/record.proto
                         ${PROJECT_SOURCE_DIR}/core/proto/campaign.proto
                         ${PROJECT_SOURCE_DIR}/core/proto/agent_state.proto
                         ${PROJECT_SOURCE_DIR}/core/proto/world_checkpoint.proto
                  IMPORT_DIRS ${PROJECT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}/gen)
add_library(bioforage_proto STATIC ${BIOFORAGE_PROTO_SRCS})
target_include_directories(bioforage_proto PUBLIC ${PROJECT_BINARY_DIR}/gen)
target_link_libraries(bioforage_proto PUBLIC protobuf::libprotobuf)

# Unity builds: each library's units compiled in batches of BIOFORAGE_UNITY_BATCH, one
# compiler run per batch, so the headers every unit includes (nlohmann-json, spdlog and fmt,
# Protobuf, OpenCV) are parsed and their templates instantiated and optimised once per batch, not
# once per unit (docs/performance.md, "Build time"). Our libraries and executables only: the
# generated Protobuf code (bioforage_proto) and the tests are compiled unit by unit. A unit that
# cannot share a batch (a name in its anonymous namespace that another unit of its library also
# defines) is listed below with SKIP_UNITY_BUILD_INCLUSION.
option(BIOFORAGE_UNITY "Unity build of our libraries and executables" ON)
set(BIOFORAGE_UNITY_BATCH 8 CACHE STRING "Units per batch of the unity build")
set_target_properties(bioforage_proto PROPERTIES UNITY_BUILD OFF)
set(CMAKE_UNITY_BUILD ${BIOFORAGE_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE ${BIOFORAGE_UNITY_BATCH})
add_subdirectory(core)
add_subdirectory(transport)
add_subdirectory(process)
add_subdirectory(world)
add_subdirectory(agent)
add_subdirectory(supervisor)
add_subdirectory(viz)
add_subdirectory(app)
add_subdirectory(examples)
set(CMAKE_UNITY_BUILD OFF)
set_source_files_properties(world/camera.cc DIRECTORY world PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON)  # GCC's -Wsubobject-linkage in a batch
set_source_files_properties(app/report/faults.cc app/report/html.cc DIRECTORY app PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON)  # Num, Letters; Table (markdown.cc's)

# The tests need GoogleTest (scripts/deps test); a tree configured for the demo alone, without
# it, has no test targets, and ./scripts/test configures it again once it is installed.
if(BUILD_TESTING)
  find_package(GTest QUIET)
  if(GTest_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(STATUS "GoogleTest not found: no tests in this tree (scripts/deps test installs it)")
  endif()
  # Benchmarks print figures and assert nothing: not tests, and built without GoogleTest.
  add_subdirectory(tests/bench)
endif()

# --- Install: executables in bin/, data in share/bioforage/ ---------------------------------
install(TARGETS world agent supervisor bioforage bench_pingpong RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY configs/arenas configs/bench configs/campaigns DESTINATION ${BIOFORAGE_DATA_RELDIR})
install(FILES configs/default.textproto configs/cyclonedds.xml configs/paper_values.json DESTINATION ${BIOFORAGE_DATA_RELDIR})
install(FILES idl/bioforage.idl DESTINATION ${BIOFORAGE_DATA_RELDIR}/idl)
install(PROGRAMS scripts/report_plots.py DESTINATION ${BIOFORAGE_DATA_RELDIR}/scripts)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# --- A Debian package: cpack -G DEB in the build folder ---------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME bioforage)
set(CPACK_PACKAGE_CONTACT "bioforage developers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_STRIP_FILES ON)
include(CPack)
