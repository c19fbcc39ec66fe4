cmake_minimum_required(VERSION 3.22)
project(bioforage VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Labour division in identical spiking bio-robots, distributed over DDS")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
option(BUILD_TESTING "Build the unit and integration tests" ON)
include(GNUInstallDirs)

# Every dependency comes from Debian bookworm packages (scripts/deps installs them).
find_package(CycloneDDS REQUIRED)
include(${CycloneDDS_DIR}/idlc/Generate.cmake OPTIONAL)
find_package(Bullet REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)
find_package(Protobuf REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # bioforage certs, and the credential checks of --secure

# The interpreter `bioforage report` runs the plotting script with (needs numpy and
# matplotlib: Debian's /usr/bin/python3 has them, a bare pyenv build does not). Overridable at
# configure time (-DBIOFORAGE_PYTHON=...) and at run time (--python).
find_program(BIOFORAGE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BIOFORAGE_PYTHON)
  find_program(BIOFORAGE_PYTHON NAMES python3)
endif()
set(BIOFORAGE_PYTHON ${BIOFORAGE_PYTHON} CACHE FILEPATH "Python 3 with numpy and matplotlib")

set(BIOFORAGE_WARNINGS -Wall -Wextra)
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

add_subdirectory(core)
add_subdirectory(transport)
add_subdirectory(process)
add_subdirectory(world)
add_subdirectory(agent)
add_subdirectory(supervisor)
add_subdirectory(viz)
add_subdirectory(app)

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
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
