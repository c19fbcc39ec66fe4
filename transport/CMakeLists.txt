# transport: the only library that includes <dds/dds.h>. The DDS types come from idl/ through
# Cyclone's idlc (C); each topic is declared once in topics.h (name, descriptor, QoS, partition),
# convert.h turns samples into the plain structs of core/messages.h, cyclone_log.h summarises
# Cyclone's own repeated warnings.
idlc_generate(TARGET bioforage_idl FILES ${PROJECT_SOURCE_DIR}/idl/bioforage.idl
              DEFAULT_EXTENSIBILITY final)
get_target_property(_idl_srcs bioforage_idl INTERFACE_SOURCES)
get_target_property(_idl_incs bioforage_idl INTERFACE_INCLUDE_DIRECTORIES)

set(_xml ${PROJECT_SOURCE_DIR}/configs/cyclonedds.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_xml})
file(READ ${_xml} BIOFORAGE_DDS_XML_TEXT)
configure_file(loopback_config.cc.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cc @ONLY)

file(GLOB _srcs CONFIGURE_DEPENDS *.cc)
add_library(bioforage_transport STATIC ${_srcs} ${_idl_srcs}
            ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cc)
target_include_directories(bioforage_transport PUBLIC ${_idl_incs})
target_link_libraries(bioforage_transport PUBLIC bioforage_core CycloneDDS::ddsc Threads::Threads
                      OpenSSL::Crypto ${CMAKE_DL_LIBS}
                      PRIVATE spdlog::spdlog)
target_compile_options(bioforage_transport PRIVATE ${BIOFORAGE_WARNINGS})
bioforage_precompile(bioforage_transport <dds/dds.h> <spdlog/spdlog.h>
                     "${PROJECT_BINARY_DIR}/gen/core/proto/config.pb.h")

# bench_pingpong's fixed-size frame (idl/bioforage_bench.idl, the shared-memory trial): not part
# of the contract; only bench_pingpong links it, with transport/bench_topics.h.
idlc_generate(TARGET bioforage_bench_idl FILES ${PROJECT_SOURCE_DIR}/idl/bioforage_bench.idl
              DEFAULT_EXTENSIBILITY final)
