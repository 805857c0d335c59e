# Rapeseed (canola, Brassica napus): a seed library file, read by a scene as
#   material: {from: ../materials/rapeseed.yaml}
# (docs/scenes.md "Seed library"). Units: SI (m, kg, Pa). Each value names its kind:
#   [measured]  a physical measurement of the seeds, with its source;
#   [DEM]       a value calibrated for DEM by its source (not a measurement);
#   [typical]   a typical DEM input where no measurement of this seed was found: a choice, not data.
# Where a source gives a range over moisture content, the value is within it (named).
# Published bulk figures the calibration scenes should reproduce (configs/calibration/):
#   bulk density 666 to 739 kg/m^3 over varieties and 5 to 24 % moisture (w.b.)    [measured]
#     Razavi, Yeganehzad and Sadeghi 2009, "Moisture dependent physical properties of canola
#     seeds", J. Agric. Sci. Technol. 11(3):309-322 (abstract: SLM 738.8, Hyola 666.06 kg/m^3)
#   angle of repose (filling) 25.37 to 28.54 deg, (emptying) 25.48 to 28.68 deg    [measured]
#     Razavi et al. 2009, as above
contact_law: hertz_mindlin
# Diameters: a normal law around the geometric mean diameter, 1.625 to 2.02 mm over 5.27 to 23.69 %
# moisture (w.b.) [measured: Razavi et al. 2009, abstract]; mean 1.8 mm, spread 0.15 mm, clipped to
# [1.5, 2.1] mm (as configs/okb1_continuous_rapeseed.yaml).
size: {distribution: normal, mean_diameter: 0.0018, std_diameter: 0.00015, min_diameter: 0.0015, max_diameter: 0.0021, seed: 3}
density: 1100              # kg/m^3 [typical]: the particle (true) density that Razavi et al.'s bulk densities imply at a porosity near 0.36; rapeseed true densities are quoted near 1050-1150 kg/m^3
young_modulus: 1.5e8       # Pa [measured]: the modulus of elasticity of whole rapeseeds in compression tests, 125-131 MPa at 17 % and 174-180 MPa at 14 % moisture ("Strength of shell in compression test of rapeseed", Int. Agrophys. 8(2):245-250, 1994, abstract): between the two
poisson_ratio: 0.25        # [typical]: oilseed DEM studies use 0.25 to 0.4
restitution: 0.5           # seed-seed [typical]: within the range Wojtkowski, Pecen, Horabik and Molenda 2010 ("Rapeseed impact against a flat surface: physical testing and DEM simulation with two contact models", Powder Technol. 198:61-68) report for rapeseed impacts; read from their figures, not a table value
friction: 0.40             # seed-seed sliding [typical]: Chen 2019 (Int. Agrophys. 33(1):61-66) measures the internal friction angle of rapeseed at 23.9 to 35.0 deg (tan: 0.44 to 0.70), which bounds the sliding friction of spheres from above
# Rolling friction (its source's convention, EDEM's, puts the torque at mu_r R_i Fn with R_i about the radius r;
#   pressdem's is mu_r R* Fn with R* = r/2 between equal balls, docs/scenes.md "Rolling resistance":
#   the ball-ball value here is twice the source's so that the torque is the same; against a wall
#   R* = r and the value is the source's)
rolling_resistance: constant_torque
rolling_friction: 0.10     # seed-seed [typical]: 0.05, a rolling friction coefficient of near-spherical seeds in EDEM studies, doubled (see above)
wall_young_modulus: 2.0e11 # Pa: steel [typical handbook value]
wall_poisson_ratio: 0.3    # steel [typical handbook value]
wall_restitution: 0.5      # seed-steel [typical]: as restitution (Wojtkowski et al. 2010, above)
wall_friction: 0.36        # seed-steel sliding [measured]: galvanized iron 0.301 to 0.419 (Razavi et al. 2009, abstract), stainless steel 0.25 to 0.50 (Chen 2019, Int. Agrophys. 33(1):61-66, abstract): the middle of Razavi's range
wall_rolling_friction: 0.05 # seed-steel [typical]: as rolling_friction
# The angle-of-repose checks of these two (docs/validation.md "Calibration"): on a floor that holds the
# heap's foot the seed-seed 0.10 gives 26.6 deg, inside the measured range above; on a steel floor
# with the seed-steel 0.05 the foot's balls roll away (14.8 deg), 0.3 gives 24.2 deg. Not tuned here.
