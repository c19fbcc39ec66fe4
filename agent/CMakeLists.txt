# agent: perception, the spiking network and threshold adaptation (pure, no DDS), and the agent
# node (main.cc), the DDS adapter.
file(GLOB _srcs CONFIGURE_DEPENDS *.cc)
list(FILTER _srcs EXCLUDE REGEX ".*/(main|node)\\.cc$")
add_library(bioforage_agent STATIC ${_srcs})
target_link_libraries(bioforage_agent PUBLIC bioforage_core spdlog::spdlog ${OpenCV_LIBS} Eigen3::Eigen)
target_compile_options(bioforage_agent PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_precompile(bioforage_agent <Eigen/Core> <opencv2/core.hpp> <spdlog/spdlog.h>
                     "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")

# The agent node (node.cc): the DDS adapter of any controller, for the agent and for a user's own
# controller programs (examples/, docs/controllers.md).
add_library(bioforage_agent_node STATIC node.cc)
target_link_libraries(bioforage_agent_node PUBLIC bioforage_agent bioforage_transport
                                                  bioforage_process)
target_compile_options(bioforage_agent_node PRIVATE ${BIOFORAGE_WARNINGS})

add_executable(agent main.cc)
target_link_libraries(agent PRIVATE bioforage_agent_node)
target_compile_options(agent PRIVATE ${BIOFORAGE_WARNINGS})
