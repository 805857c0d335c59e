pressdem_add_test(physics_impact
  SOURCES test_impact.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_rolling
  SOURCES test_rolling.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_critical_step
  SOURCES test_critical_step.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_bed
  SOURCES test_bed.cpp
  LABELS physics
  LIBS pressdem_physics)
