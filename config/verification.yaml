# Stiffness verification (beyond the thesis): snakemake -j2 stiffness_verification
# writes results/verification/: both stiffness models against our finite-element reference
# (gearcrack.mechanics.fe) and against ISO 6336-1 method B (gearcrack.mechanics.iso6336), with two figures.
fe:
  # The pinion of each gearbox file, with its mating gear and rack keys.
  gears:
    thesis: config/gearboxes/thesis.yaml
    example_metric: config/gearboxes/example_metric.yaml
  crack_angle_deg: 45  # nu, as the thesis studies
  crack_levels_percent: [0, 10, 25, 50, 79]  # percent of each model's full crack (79: the largest)
  contact_positions: 11  # load points from the start (0) to the end (1) of the path of contact
  plane: stress  # stress (thin gear, E) or strain (wide gear)
  element_size_modules: 0.05  # element size along the loaded tooth, in modules
  # Mesh convergence on the thesis pinion: two refinements (element size halved twice).
  convergence_gear: thesis
  convergence_element_sizes_modules: [0.1, 0.05, 0.025]
  convergence_crack_levels_percent: [0, 50]

iso6336:
  # Standard pairs (zero profile shift) with the module, face width, material and rack of
  # this gearbox file; the 17-tooth pinion is left out: a 1.25/0.38 rack undercuts it (the
  # fillet model needs 17.1 teeth).
  gearbox: config/gearboxes/thesis.yaml
  pairs: [[18, 36], [19, 48], [25, 45], [30, 60], [40, 80], [50, 100], [100, 100]]

# Crack verification (beyond the thesis): snakemake -j2 crack_verification writes
# results/verification/sif.csv, sif_convergence.csv, sif_tooth.csv, crack_path.csv and figures.
sif:
  # The edge-cracked strip of Tada, Paris & Irwin: width W, length 2 x half_length (ends loaded).
  width_m: 0.01
  half_length_m: 0.03
  a_over_w: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
  shear_a_over_w: [0.9, 0.95, 0.98]  # in-plane shear: the deep-crack limit of K_II
  element_sizes_of_width: [0.05, 0.025, 0.0125]  # two refinements; the last gives sif.csv
  # The cracked pinion tooth: compliance increase against the energy-release integral of its K.
  tooth:
    gear: config/gearboxes/thesis.yaml
    levels_percent: [5, 7.5, 10, 12.5, 15, 17.5, 20, 22.5, 25, 27.5, 30, 32.5, 35, 37.5, 40, 42.5, 45, 47.5, 50]
    contact_positions: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]  # the faces touch on the lower path

crack_path:
  # Lewicki & Ballarini (1997): their test gear with four rim thicknesses (backup ratios).
  gearbox: config/gearboxes/lewicki_ballarini.yaml
  backup_ratios: {3.3: tooth, 1.0: tooth, 0.5: either, 0.3: rim}
  # Solid pinions whose grown path is set beside the configured straight crack (45 degrees).
  solid:
    thesis: config/gearboxes/thesis.yaml
