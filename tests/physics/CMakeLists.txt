pressdem_add_test(physics_impact
  SOURCES test_impact.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_rolling
  SOURCES test_rolling.cpp
  LABELS physics
  LIBS pressdem_physics)
