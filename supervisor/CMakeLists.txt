# supervisor: the activation sequence and the run log (pure, no DDS), and the supervisor node
# (main.cc), the DDS adapter.
file(GLOB _srcs CONFIGURE_DEPENDS *.cc)
list(FILTER _srcs EXCLUDE REGEX ".*/main\\.cc$")
add_library(bioforage_supervisor STATIC ${_srcs})
target_link_libraries(bioforage_supervisor PUBLIC bioforage_core spdlog::spdlog)
target_compile_options(bioforage_supervisor PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_precompile(bioforage_supervisor <nlohmann/json.hpp> <spdlog/spdlog.h>
                     "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")

add_executable(supervisor main.cc)
target_link_libraries(supervisor PRIVATE bioforage_supervisor bioforage_transport
                      bioforage_process)
target_compile_options(supervisor PRIVATE ${BIOFORAGE_WARNINGS})
