# Fault kinds beyond the crack (issue 22; gearcrack.mechanics.faults), two targets outside the
# default one:
#   snakemake -j2 fault_verification     both stiffness models against our FE, every kind
#   snakemake -j2 fault_identification   the sweep fault_kinds (config.yaml) and a classifier
fault_verification:
  # The pinion of each gearbox file; each kind's sizes at 100 % (the schema's fault.<kind>).
  gears:
    thesis:
      gearbox: config/gearboxes/thesis.yaml
      fault:
        spall: {start_m: 1.0e-3, length_m: 3.0e-3, width_m: 8.0e-3, depth_m: 2.0e-4}
        pitting: {count: 30, radius_m: 3.0e-4, depth_m: 1.5e-4, band_start_m: 0.5e-3,
          band_length_m: 3.0e-3}
        chipping: {length_m: 8.0e-3, height_m: 2.0e-3}
        breakage: {tip_loss_m: 2.0e-3}
    example_metric:
      gearbox: config/gearboxes/example_metric.yaml
      fault:
        spall: {start_m: 0.5e-3, length_m: 2.5e-3, width_m: 10.0e-3, depth_m: 1.5e-4}
        pitting: {count: 30, radius_m: 2.5e-4, depth_m: 1.2e-4, band_start_m: 0.3e-3,
          band_length_m: 2.5e-3}
        chipping: {length_m: 10.0e-3, height_m: 1.5e-3}
        breakage: {tip_loss_m: 1.2e-3}
  levels_percent: [0, 33.3, 66.7, 100]  # healthy and three severities of each kind
  contact_positions: 11  # from the start (0) to the end (1) of the tooth's path of contact
  plane: stress
  element_size_modules: 0.05  # along the loaded tooth, as the crack's FE
  # Mesh convergence, every kind at 100 % on this gear: element size halved twice.
  convergence_gear: thesis
  convergence_element_sizes_modules: [0.1, 0.05, 0.025]

identification:
  sweep: fault_kinds  # one study per fault kind (config.yaml sweep_settings)
  snr_db: [20, 10, 0]  # against the healthy signal's AC RMS, as the noise study
  # Monitoring campaigns per SNR and kind (every level in each): to train on, to test on.
  training_realizations: 100
  realizations: 40
  # Levels below this share of a kind's largest are neither trained on nor tested: they are
  # the analysis's near-healthy baseline (0.5 %, 1 %), healthy by any measure.
  smallest_level_percent: 5
  train_seed: 1
  test_seed: 2
  trees: 200  # random forest
  # A record's features: the catalogue's indicators and the tooth energy profile of its TSA
  # residual and difference signal (profile_teeth, profile_bins_per_tooth: the schema's
  # defaults; modelling note 30).
  importance_snr_db: 20  # the SNR of the indicators that carry each decision
  top_indicators: 5
