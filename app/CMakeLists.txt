# app: the tools on top of every layer, themselves three libraries in one direction (each may use
# only those before it; tests/layers.cmake checks the includes): runs/ (a run's record read back
# and its measures, run ids, shard folders), report/ (the reports and `bioforage report`),
# campaign/ (specs, the runner, Slurm, `bioforage campaign`); then cli/ (the subcommands run |
# record | render | campaign | report ...), a library too so tests call them in-process;
# cli/main.cc is the `bioforage` executable.
foreach(_lib runs report campaign)
  file(GLOB _srcs_${_lib} CONFIGURE_DEPENDS ${_lib}/*.cc)
  add_library(bioforage_${_lib} STATIC ${_srcs_${_lib}})
  target_compile_options(bioforage_${_lib} PRIVATE ${BIOFORAGE_WARNINGS})
  bioforage_tool_code(bioforage_${_lib})
  if(NOT _lib STREQUAL "runs")  # runs/ is one unity batch: a precompiled header saves nothing
    bioforage_precompile(bioforage_${_lib} <nlohmann/json.hpp> <spdlog/spdlog.h>
                         "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")
  endif()
endforeach()
target_link_libraries(bioforage_runs PUBLIC bioforage_core bioforage_process)
target_link_libraries(bioforage_report PUBLIC bioforage_runs bioforage_core bioforage_process
                      bioforage_viz)
target_link_libraries(bioforage_campaign PUBLIC bioforage_report bioforage_runs bioforage_core
                      bioforage_process)

file(GLOB _cli_srcs CONFIGURE_DEPENDS cli/*.cc)
list(FILTER _cli_srcs EXCLUDE REGEX ".*/main\\.cc$")
add_library(bioforage_cli STATIC ${_cli_srcs})
target_link_libraries(bioforage_cli PUBLIC bioforage_campaign bioforage_viz bioforage_transport
                      bioforage_process bioforage_agent bioforage_world bioforage_supervisor
                      OpenSSL::Crypto)  # OpenSSL: certs; world, supervisor: --executor inproc
target_compile_options(bioforage_cli PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_tool_code(bioforage_cli)
bioforage_precompile(bioforage_cli <nlohmann/json.hpp> <opencv2/core.hpp> <spdlog/spdlog.h>
                     "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")
# The optional OpenCV modules (top CMakeLists.txt): only the two files that use them see it.
set_source_files_properties(cli/render.cc PROPERTIES
    COMPILE_DEFINITIONS BIOFORAGE_HAVE_VIDEOIO=$<BOOL:${BIOFORAGE_HAVE_VIDEOIO}>)
set_source_files_properties(cli/run_watch.cc PROPERTIES
    COMPILE_DEFINITIONS BIOFORAGE_HAVE_HIGHGUI=$<BOOL:${BIOFORAGE_HAVE_HIGHGUI}>)

add_executable(bioforage cli/main.cc)
target_link_libraries(bioforage PRIVATE bioforage_cli)
target_compile_options(bioforage PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_tool_code(bioforage)

# The bare DDS round trip of a tick (ping/pong over our topics), the floor `bioforage bench`
# measures first; built and installed with it.
add_executable(bench_pingpong bench_pingpong.cc)
target_link_libraries(bench_pingpong PRIVATE bioforage_transport bioforage_process
                      bioforage_bench_idl)  # the fixed-size frame of the shm trial
target_compile_options(bench_pingpong PRIVATE ${BIOFORAGE_WARNINGS})
add_dependencies(bioforage bench_pingpong)
