# Controllers of one's own, each its own program linking the agent node library
# (docs/controllers.md): built into build/bin beside `agent`, where `bioforage run` finds a
# controller's program given by its bare name.
add_executable(random_forager random_forager.cc)
target_link_libraries(random_forager PRIVATE bioforage_agent_node)
target_compile_options(random_forager PRIVATE ${BIOFORAGE_WARNINGS})
