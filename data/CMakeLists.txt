# Built-in heart-in-torso generator, fibre rules, electrodes, anatomy import.
file(GLOB data_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
beatfield_module(data SOURCES ${data_sources} DEPS beatfield::core CGAL::CGAL)
