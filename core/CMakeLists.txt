# core: config, colours, plain types, metrics, record I/O, small utilities. Links no DDS.
# The embedded default experiment.
set(_default ${PROJECT_SOURCE_DIR}/configs/default.textproto)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_default})
file(READ ${_default} BIOFORAGE_DEFAULT_CONFIG_TEXT)
configure_file(default_config.cc.in ${CMAKE_CURRENT_BINARY_DIR}/default_config.cc @ONLY)

file(GLOB _srcs CONFIGURE_DEPENDS *.cc util/*.cc)
add_library(bioforage_core STATIC ${_srcs} ${CMAKE_CURRENT_BINARY_DIR}/default_config.cc)
# Headers are included as "core/...", "world/...": the project root is the include root.
target_include_directories(bioforage_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bioforage_core PUBLIC bioforage_proto nlohmann_json::nlohmann_json)
target_compile_options(bioforage_core PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_precompile(bioforage_core <google/protobuf/message.h> <nlohmann/json.hpp>
                     "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")
