# world: Bullet physics, sensor rendering and lockstep bookkeeping (pure, no DDS), and the world
# node (main.cc), the DDS adapter.
file(GLOB _srcs CONFIGURE_DEPENDS *.cc)
list(FILTER _srcs EXCLUDE REGEX ".*/main\\.cc$")
add_library(bioforage_world STATIC ${_srcs})
target_include_directories(bioforage_world SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
target_link_libraries(bioforage_world PUBLIC bioforage_core spdlog::spdlog ${BULLET_LIBRARIES} ${OpenCV_LIBS})
target_compile_options(bioforage_world PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_precompile(bioforage_world <btBulletDynamicsCommon.h> <opencv2/core.hpp> <spdlog/spdlog.h>
                     "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")

add_executable(world main.cc)
target_link_libraries(world PRIVATE bioforage_world bioforage_transport bioforage_process)
target_compile_options(world PRIVATE ${BIOFORAGE_WARNINGS})
