# Ionic models, single cells, monodomain solver, stimulation, activation maps.
file(GLOB ep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
beatfield_module(ep SOURCES ${ep_sources}
  DEPS beatfield::core)
