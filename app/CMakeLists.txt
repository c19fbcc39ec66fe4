# app: the tools on top of every layer. campaign/ (campaigns and reports) and cli/ (the
# subcommands run | record | render | campaign | report) are libraries, so tests call them
# in-process; cli/main.cc is the `bioforage` executable.
file(GLOB _campaign_srcs CONFIGURE_DEPENDS campaign/*.cc report/*.cc)
add_library(bioforage_campaign STATIC ${_campaign_srcs})
target_link_libraries(bioforage_campaign PUBLIC bioforage_core bioforage_process bioforage_viz)
target_compile_options(bioforage_campaign PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_tool_code(bioforage_campaign)
bioforage_precompile(bioforage_campaign <nlohmann/json.hpp> <spdlog/spdlog.h>
                     "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")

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
