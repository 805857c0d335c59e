pressdem_add_test(geometry_thread_solid
  SOURCES test_thread_solid.cpp
  LABELS geometry
  LIBS pressdem_geometry)
pressdem_add_test(geometry_worm
  SOURCES test_worm.cpp
  LABELS geometry
  LIBS pressdem_geometry)
pressdem_add_test(geometry_simple_walls
  SOURCES test_simple_walls.cpp test_helicoid_patch.cpp
  LABELS geometry
  LIBS pressdem_geometry)
