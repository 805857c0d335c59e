pressdem_add_test(geometry_thread_solid
  SOURCES test_thread_solid.cpp
  LABELS geometry
  LIBS pressdem_geometry)
