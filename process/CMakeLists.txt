# process: what every executable shares: flags (CLI11), --version, stop signals, child
# processes, domain locks, exit codes, logging. No DDS.
add_custom_target(bioforage_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cc -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cc
  COMMENT "version stamp")
file(GLOB _srcs CONFIGURE_DEPENDS *.cc)
add_library(bioforage_process STATIC ${_srcs} ${CMAKE_CURRENT_BINARY_DIR}/version.cc)
add_dependencies(bioforage_process bioforage_version_stamp)
target_link_libraries(bioforage_process PUBLIC bioforage_core CLI11::CLI11 spdlog::spdlog
                      Threads::Threads)
target_compile_options(bioforage_process PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_tool_code(bioforage_process)
bioforage_precompile(bioforage_process <spdlog/spdlog.h>
                     "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")
target_compile_definitions(bioforage_process PRIVATE
    BIOFORAGE_BIN_TO_DATA="${BIOFORAGE_BIN_TO_DATA}"
    BIOFORAGE_PYTHON="${BIOFORAGE_PYTHON_DEFAULT}")
