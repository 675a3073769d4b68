# Hyperelastic P2 solid, materials, active stress, dynamics, cavity volumes, Land 2015 benchmark.
file(GLOB mechanics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
beatfield_module(mechanics SOURCES ${mechanics_sources}
  DEPS beatfield::core CGAL::CGAL)
