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
## Two OpenMP threads on a shared two-core machine: spinning waits cost 10x the work, so let idle
## threads sleep (the results do not depend on it).
set_tests_properties(physics_bed PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
