# viz: pictures of runs (top-down drawing, render of records). OpenCV, no DDS, no Bullet.
file(GLOB _srcs CONFIGURE_DEPENDS *.cc)
add_library(bioforage_viz STATIC ${_srcs})
target_link_libraries(bioforage_viz PUBLIC bioforage_core ${OpenCV_LIBS})
target_compile_options(bioforage_viz PRIVATE ${BIOFORAGE_WARNINGS})
