# gearcrack workflow configuration.
# `studies` lists what `snakemake -j2` builds; each name is a key of `study_settings`.
# Build one study only:  snakemake -j2 --config 'studies=[thesis]'
studies: [thesis, thesis_ode15s, thesis_fillet_foundation]
# `sweeps` lists the parameter sweeps to build (each a key of `sweep_settings`, below); none by
# default.  Build the example:  snakemake -j2 --config 'sweeps=[speed]'
sweeps: []
# `measurements` lists the measured records to analyse (each a key of `measurement_settings`,
# at the end); none by default.  The example needs the records' folder (not shipped):
#   GEARCRACK_DATA_DIR=/path/to/realdata snakemake -j2 --config 'measurements=[spectraquest]'
measurements: []

study_settings:
  thesis:
    # Tables 3.1 and 4.1 of the thesis.
    gearbox: config/gearboxes/thesis.yaml

    crack: &thesis_crack
      angle_deg: 45  # nu, crack against the tooth centre line (section 3.2)
      q1_step_m: 1.0e-4  # 0.1 mm steps of q1 up to q1_max (eq 3.26)
      q2_step_m: 1.0e-4  # then 0.1 mm steps of q2 ...
      q2_max_fraction: 0.6  # ... up to 60 % of q1_max: 80 % of the full crack (section 3.2)
      # Extra levels (percent of the full crack 2 q1_max, modelling note 9) for the
      # frequency-domain FGP baseline of section 5.3.
      extra_levels_percent: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
      # Cracks of Table 3.2 drawn in Figures 3.7 and 3.12, [q1, q2] in m; where q2 > 0 the
      # crack runs to the centre line first (q1 = q1_max).
      sample_cracks_m: [[1.4e-3, 0], [3.1e-3, 0], [3.9e-3, 1.1e-3], [3.9e-3, 2.4e-3]]
      cracked_tooth: 9  # pinion tooth with the crack; tooth i enters mesh at 2 pi i / N1 (note 23)

    stiffness: &thesis_stiffness
      # thesis: the thesis's cantilever on the base circle on a rigid body (Tian 2004);
      # fillet_foundation: the real rack-generated tooth with its root fillet on a flexible
      # body (Sainsot et al. 2004), about 2.4 x softer here (see thesis_fillet_foundation).
      model: thesis
      samples_per_mesh: 200  # pinion-angle samples per mesh period (3800 per revolution)
      quadrature_nodes: 48  # Gauss-Legendre nodes per sub-interval (converged to 1e-5)
      # Case 4 of the printed model lets the cracked section reach zero thickness; 0 keeps
      # that (the cracked tooth then carries nothing near its tip), > 0 floors the section
      # at this fraction of the healthy one (modelling note 19).
      min_section_fraction: 0.0

    fourier: &thesis_fourier
      mesh_harmonics: 40  # R of eq 4.8 (section 4.2)
      shaft_harmonics: 80  # L of eq 4.9 (section 4.3)
      max_sweeps: 20  # alternating least squares sweeps for eq 4.9 at most ...
      tolerance: 1.0e-3  # ... stopping when a sweep lowers the error by less (relative)

    dynamics: &thesis_dynamics
      # fourier: k_t(t) from eq 4.8 (healthy) / eq 4.9 (cracked), as the thesis;
      # interpolate: the computed k_t itself, periodically interpolated (no fit error).
      stiffness_model: fourier
      # printed: eq 4.1 as printed (+F on both y1 and y2), what the thesis computed
      # (modelling note 14); newton: -F on the gear, consistent with Newton's third law.
      mesh_force_sign: printed
      # as_printed: Table 4.1's M1 and M2, which do not balance through 48/19 (modelling
      # note 6): the drive decelerates uniformly and the mesh carries 541 N instead of 420 N.
      # The thesis integrated exactly these torques with a stiffness that depends on time
      # only, so this is what it simulated; balanced (M2 = M1 N2/N1) scales the vibration by
      # about 420/541 and leaves the normalized indicators (kurtosis, S_r, S_alpha, FGP)
      # nearly unchanged.
      torque: as_printed
      # periodic: the steady state directly (no transient); settle: integrate from the static
      # equilibrium through settling_time_s; bdf: scipy's BDF with the analytic Jacobian and
      # rtol/atol (slow; for comparisons); bdf_absolute: all 12 states in absolute
      # coordinates, as a direct implementation of eqs 4.1-4.6 would (see thesis_ode15s and
      # modelling note 15), scipy's BDF algorithm batched over a job's levels (gearcrack.dynamics.bdf).
      method: periodic
      steps_per_sample: 64  # exponential-midpoint steps per output sample (converged 5e-4)
      # Crack levels per simulation job: two jobs for the 72 levels, one per core (a job
      # starts in ~1.5 s, a level costs ~0.06 s; bdf_absolute solves a job's levels together).
      levels_per_job: 36
      settling_time_s: 0.2  # used by settle and bdf
      rtol: 1.0e-8  # used by bdf
      atol: 1.0e-14  # used by bdf [m, rad, m/s, rad/s alike]

    record: &thesis_record
      sample_rate_hz: 10000  # 0.1 ms sampling (section 4.2)
      duration_s: 0.1  # 1000 samples, 3 revolutions at 30 Hz (modelling note 20)


    analysis: &thesis_analysis
      signal_variable: y1  # pinion vertical displacement, the signal of chapter 5
      n_mesh_harmonics: 8  # Method 1 removes fm ... 8 fm (section 5.2.1) ...
      n_shaft_harmonics: 10  # ... and f1 ... 10 f1
      # two_sided: exact real residual; thesis: only positive-frequency bins zeroed and the
      # imaginary part dropped (half of each removed component survives), as the thesis did
      # (modelling note 21).
      method1_variant: two_sided
      remove_mean: false  # keep the DC bin, as the thesis
      # Baseline of the frequency-domain FGP (section 5.3): healthy + 0.1 % ... 0.9 %
      baseline_levels_percent: [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
      threshold_sigma: 3  # one-sided r_bar + 3 sigma0 of FGP, FGP1 and frequency FGP (note 10)
      std_ddof: 1  # sigma0 as MATLAB's std
      detection:  # earliest-detection table (our Table 5.1; thresholds ours, modelling note 25)
        change_percent: 10  # |change from reference| of kurtosis, RMS, S_r, S_alpha, ...
        fgp_percent: 1  # rise of FGP / FGP1 above the reference value, percentage points
        frequency_fgp_percent: 1  # rise of the frequency-domain FGP above healthy

    # Beyond the thesis: the indicators under measurement noise (noise.nc,
    # noise_detection.csv/.md, noise figures 1-4).  White Gaussian noise at each SNR
    # (20 log10 of the healthy vibration RMS over the noise std); each realization is one
    # monitoring campaign with its own noisy healthy reference and baselines.
    noise: &thesis_noise
      snr_db: [40, 20, 10, 0]
      realizations: 100  # >= 2/false_alarm - 1 = 99 for the two-sided quantile thresholds
      seed: 20261214
      noise_model: white
      method2_reference: record  # one noisy healthy record (synchronous: its TSA part)
      tsa_method: fourier
      false_alarm: 0.02  # healthy threshold: 1 % in each tail (FGPs: 2 % one-sided, up)
      required_probability: 0.9  # detected where >= 90 % of the campaigns alarm
      threshold: quantile
      rising_indicators: [fgp, fgp1, frequency_fgp]  # exceedance counts: one-sided up
      example_levels_percent: [0, 20, 40, 60, 80]  # TSA residual of noise figure 4
      figure_snr_db: 20  # SNR of noise figures 2 and 3

    # Set our numbers beside the thesis's in validation.csv/.md, with the solver-emulating
    # study next to them (when it is built too).
    validation:
      against_thesis: true
      companion: thesis_ode15s
      stiffness_companion: thesis_fillet_foundation

  # The thesis study solved the way the thesis most likely solved it (modelling note 15): all 12
  # states in absolute coordinates (angles growing with the rotation) with a BDF solver at
  # MATLAB ode15s's default tolerances, recording from t = 0 without settling.  Its solver
  # error is larger than the vibration; the validation table sets its numbers beside the
  # converged ones to show which thesis numbers are solver artefacts.
  thesis_ode15s:
    gearbox: config/gearboxes/thesis.yaml
    crack: *thesis_crack
    stiffness: *thesis_stiffness
    fourier: *thesis_fourier
    dynamics:
      <<: *thesis_dynamics
      method: bdf_absolute
      rtol: 1.0e-3  # ode15s default RelTol
      atol: 1.0e-6  # ode15s default AbsTol
      settling_time_s: 0
    record: *thesis_record
    analysis: *thesis_analysis
    noise: *thesis_noise

  # The thesis study with the realistic stiffness model instead of the thesis's: the real
  # rack-generated tooth with its root fillet on a flexible gear body (stiffness.model
  # fillet_foundation, gearcrack.mechanics.fillet_stiffness), every other setting as the thesis study.
  # Its crack starts in the fillet and its levels are percent of its own full crack length;
  # the sample cracks are those of Table 3.2 at the same percentages.  The indicators of the
  # pinion's vertical acceleration (what an accelerometer measures) are analysed too.
  thesis_fillet_foundation:
    gearbox: config/gearboxes/thesis.yaml
    crack:
      <<: *thesis_crack
      # Table 3.2's cracks at the same percent of this model's full crack (8.65 mm).
      sample_cracks_m: [[1.55e-3, 0], [3.43e-3, 0], [4.32e-3, 1.22e-3], [4.32e-3, 2.66e-3]]
    stiffness:
      <<: *thesis_stiffness
      model: fillet_foundation
      # fillet_foundation's rules (issue 24; the schema's defaults, written out): whole sections
      # plus the crack's compliance from its stress intensity factor (tian: the thesis's
      # section rule; fe_energy: K from our FE of the tooth, right also for deep cracks loaded
      # low on the path, +30 s for the FE table), the deflection read where the line of action
      # crosses the centre line (contact: at the contact), the shear a tapered section carries
      # (uniform: eq 3.14).
      crack_section_rule: compliance
      reading_point: centre_line
      shear: tapered
    fourier: *thesis_fourier
    dynamics:
      <<: *thesis_dynamics
    record: *thesis_record
    analysis: *thesis_analysis
    noise: *thesis_noise
    also_analyse: [y1_acceleration]

  # Beyond the thesis: the thesis study with sliding friction on each tooth pair (mu = 0.05,
  # gearcrack.dynamics.friction, modelling note 33): the 8-DOF model adds x1 and x2
  # perpendicular to the line of action, the friction force and loss, and the power balance.
  # Not in the default target (a fourth study would lengthen it); build it with its
  # frictionless reference and report (results/thesis_friction/friction.md):
  #   snakemake -j2 --config 'studies=[thesis_friction]'
  thesis_friction:
    gearbox: config/gearboxes/thesis.yaml
    crack: *thesis_crack
    stiffness: *thesis_stiffness
    fourier: *thesis_fourier
    dynamics:
      <<: *thesis_dynamics
      friction:
        coefficient: 0.05  # a lubricated steel pair (Ohlendorf's range 0.03-0.1)
    record: *thesis_record
    analysis: *thesis_analysis
    noise: *thesis_noise
    also_analyse: [x1, x1_acceleration]
    # Its companion is the frictionless thesis study: friction.md sets that study's detection
    # levels beside these (the thesis's numbers are the thesis study's validation table).
    validation:
      against_thesis: false
      companion: thesis

  # A second, metric gearbox on a coarse crack grid (run end to end by the test suite):
  #   snakemake -j2 --config 'studies=[example_metric]'
  example_metric:
    gearbox: config/gearboxes/example_metric.yaml
    crack:
      angle_deg: 45
      q1_step_m: 5.0e-4
      q2_step_m: 5.0e-4
      q2_max_fraction: 0.6
      extra_levels_percent: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
      sample_cracks_m: [[1.0e-3, 0], [2.2e-3, 0], [2.58e-3, 0.6e-3], [2.58e-3, 1.4e-3]]
      cracked_tooth: 12
    stiffness:
      model: fillet_foundation  # the default for a gearbox study (the thesis model is ~3x stiff)
      samples_per_mesh: 200
      quadrature_nodes: 48
      min_section_fraction: 0.0
    fourier:
      mesh_harmonics: 40
      shaft_harmonics: 80
    dynamics:
      stiffness_model: fourier
      # The printed sign is non-conservative and makes this lightly damped gearbox flutter
      # (unstable); the Newton-consistent model is stable.
      mesh_force_sign: newton
      torque: balanced
      method: periodic
      steps_per_sample: 64
    record:
      sample_rate_hz: 20000  # Nyquist 10 kHz above 8 f_m = 5 kHz
      duration_s: 0.12  # 3 revolutions at 25 Hz

  # Beyond the thesis (issue 22): the base of the fault-identification sweep fault_kinds (one
  # study per fault.kind), built by `snakemake -j2 fault_identification`, not by the default
  # target.  The thesis gearbox with fillet_foundation; the pinion's acceleration is analysed.
  # Each kind's sizes are those at 100 %; its levels are percent of them (the crack's: percent
  # of its full length, up to 80 %).
  fault_base:
    gearbox: config/gearboxes/thesis.yaml
    crack:
      <<: *thesis_crack
      q1_step_m: 4.0e-4  # 16 crack levels up to 80 %
      q2_step_m: 4.0e-4
      extra_levels_percent: [0.5, 1.0]
      sample_cracks_m: []
    fault:
      spall: {start_m: 1.0e-3, length_m: 3.0e-3, width_m: 8.0e-3, depth_m: 2.0e-4,
        levels_percent: &fault_levels [0.5, 1, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65,
          70, 75, 80, 85, 90, 95, 100]}
      # pits the size of those measured on the PHM-BGU rig (1.6 mm across, 0.2 mm deep)
      pitting: {count: 16, radius_m: 8.0e-4, depth_m: 2.0e-4, band_start_m: 0.3e-3,
        band_length_m: 4.5e-3, levels_percent: *fault_levels}
      # 3.5 mm down from the tip: past the double-pair zone at the tip (2.7 mm) into the
      # single-pair zone, where the chip has no neighbour pair to share the load
      chipping: {length_m: 12.0e-3, height_m: 3.5e-3, levels_percent: *fault_levels}
      breakage: {tip_loss_m: 2.0e-3, levels_percent: *fault_levels}
    stiffness:
      <<: *thesis_stiffness
      model: fillet_foundation
    fourier: *thesis_fourier
    dynamics:
      <<: *thesis_dynamics
    record:
      <<: *thesis_record
      duration_s: 0.3  # 9 revolutions: the campaigns' synchronous averages hold 9
    analysis:
      <<: *thesis_analysis
      signal_variable: y1_acceleration
      baseline_levels_percent: [0, 0.5, 1.0]
    noise: *thesis_noise

# Parameter sweeps (gearcrack.study.sweep): a grid of studies from one base study.  Keys are dotted
# paths into the base study's settings or, with a gearbox. prefix, into its gearbox file; grid
# axes form a Cartesian product, zip keys vary together, overrides apply to every point.
# Results: results/sweeps/NAME/ (points/ID/..., points.csv, summary.nc, summary.csv, figures,
# report.md).
sweep_settings:
  # The thesis gearbox over input speed, so that the mesh frequency N1 f1 (1.9-5.7 kHz)
  # crosses the mesh-dominated mode of the 6-DOF model (3.56 kHz at the thesis's mean
  # stiffness, f1 = 187 Hz), at four mesh damping factors (Table 4.1: 3.99e-6 s).
  speed:
    study: thesis
    grid:
      # 60 kHz / f1 is a whole number of samples per revolution at every speed
      gearbox.operation.input_speed_hz: [100, 120, 125, 150, 160, 187.5, 200, 240, 250, 300]
      gearbox.mesh.damping_factor_s: [1.0e-6, 2.0e-6, 3.99e-6, 8.0e-6]
    overrides:
      # 36 crack levels: q1 and q2 in 0.2 mm steps, the baseline at 0.2 % ... 1 %
      crack.q1_step_m: 2.0e-4
      crack.q2_step_m: 2.0e-4
      crack.extra_levels_percent: [0.2, 0.4, 0.6, 0.8, 1.0]
      analysis.baseline_levels_percent: [0, 0.2, 0.4, 0.6, 0.8, 1.0]
      # 60 kHz resolves 4 f_m at the top speed (Method 1 removes 4 mesh harmonics, not 8);
      # 3 revolutions at 100 Hz, whole revolutions at every speed; 16 steps per sample keep
      # the thesis study's integration step (1 us).
      record.sample_rate_hz: 60000
      record.duration_s: 0.03
      record.whole_revolutions: true
      analysis.n_mesh_harmonics: 4
      dynamics.steps_per_sample: 16
  # Beyond the thesis (issue 22): one study per fault kind, the data of the fault classifier
  # (config/faults.yaml, `snakemake -j2 fault_identification`; not listed in sweeps).
  fault_kinds:
    study: fault_base
    grid:
      fault.kind: [crack, spall, pitting, chipping, breakage]

  # The thesis study with sliding friction on each tooth pair, mu from 0 (the thesis's model) to
  # 0.1 (gearcrack.dynamics.friction): the earliest detection against mu (the sweep figures) and
  # the friction loss and off-line-of-action vibration (friction_summary.md, fig_friction_sweep):
  #   snakemake -j2 --config 'sweeps=[friction]'
  friction:
    study: thesis
    grid:
      dynamics.friction.coefficient: [0, 0.025, 0.05, 0.075, 0.1]

# Measured records (gearcrack.study.measurements; docs/measurements.md).  Each record is a column
# of a file, healthy (the baseline of its sensor) or unknown; the rate and speed, the teeth of
# the gear on the monitored shaft and the units say how to read it.  Results:
# results/measurements/NAME/ (indicators.nc, tsa.nc, diagnosis.csv, figures, report.md).
measurement_settings:
  # A SpectraQuest gearbox diagnostics rig (NREL OpenEI submission 623, "Gearbox Fault
  # Diagnosis Data"): healthy and one broken tooth at loads 0-90 %, four accelerometers a1-a4.
  # The files are not shipped: data_dir null takes their folder from $GEARCRACK_DATA_DIR.
  # Neither the sample rate nor the units are documented, so the records are read in orders:
  # the strongest line is the mesh at order 32 of the monitored shaft, and the samples per
  # revolution of each file are the median over its four channels of the mesh line's position
  # (gearcrack.signals.order_tracking.estimate_samples_per_revolution; they grow with the load,
  # 430.15 to 432.4, as the drive slows).  docs/measurements.md tells how they were found.
  spectraquest:
    data_dir: null
    monitored_teeth: 32
    units: "1"  # not stated by the source: values as recorded
    analysis:
      segment_revolutions: 20  # 10-13 segments a record: the baseline's spread
    records:
      - {id: h00_a1, file: spectraquest_gfd/h30hz0.csv.gz, column: a1, condition: healthy, samples_per_revolution: 430.191}
      - {id: h00_a2, file: spectraquest_gfd/h30hz0.csv.gz, column: a2, condition: healthy, samples_per_revolution: 430.191}
      - {id: h00_a3, file: spectraquest_gfd/h30hz0.csv.gz, column: a3, condition: healthy, samples_per_revolution: 430.191}
      - {id: h00_a4, file: spectraquest_gfd/h30hz0.csv.gz, column: a4, condition: healthy, samples_per_revolution: 430.191}
      - {id: h10_a1, file: spectraquest_gfd/h30hz10.csv.gz, column: a1, condition: healthy, samples_per_revolution: 430.147}
      - {id: h10_a2, file: spectraquest_gfd/h30hz10.csv.gz, column: a2, condition: healthy, samples_per_revolution: 430.147}
      - {id: h10_a3, file: spectraquest_gfd/h30hz10.csv.gz, column: a3, condition: healthy, samples_per_revolution: 430.147}
      - {id: h10_a4, file: spectraquest_gfd/h30hz10.csv.gz, column: a4, condition: healthy, samples_per_revolution: 430.147}
      - {id: h20_a1, file: spectraquest_gfd/h30hz20.csv.gz, column: a1, condition: healthy, samples_per_revolution: 430.338}
      - {id: h20_a2, file: spectraquest_gfd/h30hz20.csv.gz, column: a2, condition: healthy, samples_per_revolution: 430.338}
      - {id: h20_a3, file: spectraquest_gfd/h30hz20.csv.gz, column: a3, condition: healthy, samples_per_revolution: 430.338}
      - {id: h20_a4, file: spectraquest_gfd/h30hz20.csv.gz, column: a4, condition: healthy, samples_per_revolution: 430.338}
      - {id: h30_a1, file: spectraquest_gfd/h30hz30.csv.gz, column: a1, condition: healthy, samples_per_revolution: 430.562}
      - {id: h30_a2, file: spectraquest_gfd/h30hz30.csv.gz, column: a2, condition: healthy, samples_per_revolution: 430.562}
      - {id: h30_a3, file: spectraquest_gfd/h30hz30.csv.gz, column: a3, condition: healthy, samples_per_revolution: 430.562}
      - {id: h30_a4, file: spectraquest_gfd/h30hz30.csv.gz, column: a4, condition: healthy, samples_per_revolution: 430.562}
      - {id: h40_a1, file: spectraquest_gfd/h30hz40.csv.gz, column: a1, condition: healthy, samples_per_revolution: 431.056}
      - {id: h40_a2, file: spectraquest_gfd/h30hz40.csv.gz, column: a2, condition: healthy, samples_per_revolution: 431.056}
      - {id: h40_a3, file: spectraquest_gfd/h30hz40.csv.gz, column: a3, condition: healthy, samples_per_revolution: 431.056}
      - {id: h40_a4, file: spectraquest_gfd/h30hz40.csv.gz, column: a4, condition: healthy, samples_per_revolution: 431.056}
      - {id: h50_a1, file: spectraquest_gfd/h30hz50.csv.gz, column: a1, condition: healthy, samples_per_revolution: 431.323}
      - {id: h50_a2, file: spectraquest_gfd/h30hz50.csv.gz, column: a2, condition: healthy, samples_per_revolution: 431.323}
      - {id: h50_a3, file: spectraquest_gfd/h30hz50.csv.gz, column: a3, condition: healthy, samples_per_revolution: 431.323}
      - {id: h50_a4, file: spectraquest_gfd/h30hz50.csv.gz, column: a4, condition: healthy, samples_per_revolution: 431.323}
      - {id: h60_a1, file: spectraquest_gfd/h30hz60.csv.gz, column: a1, condition: healthy, samples_per_revolution: 431.571}
      - {id: h60_a2, file: spectraquest_gfd/h30hz60.csv.gz, column: a2, condition: healthy, samples_per_revolution: 431.571}
      - {id: h60_a3, file: spectraquest_gfd/h30hz60.csv.gz, column: a3, condition: healthy, samples_per_revolution: 431.571}
      - {id: h60_a4, file: spectraquest_gfd/h30hz60.csv.gz, column: a4, condition: healthy, samples_per_revolution: 431.571}
      - {id: h70_a1, file: spectraquest_gfd/h30hz70.csv.gz, column: a1, condition: healthy, samples_per_revolution: 431.729}
      - {id: h70_a2, file: spectraquest_gfd/h30hz70.csv.gz, column: a2, condition: healthy, samples_per_revolution: 431.729}
      - {id: h70_a3, file: spectraquest_gfd/h30hz70.csv.gz, column: a3, condition: healthy, samples_per_revolution: 431.729}
      - {id: h70_a4, file: spectraquest_gfd/h30hz70.csv.gz, column: a4, condition: healthy, samples_per_revolution: 431.729}
      - {id: h80_a1, file: spectraquest_gfd/h30hz80.csv.gz, column: a1, condition: healthy, samples_per_revolution: 432.078}
      - {id: h80_a2, file: spectraquest_gfd/h30hz80.csv.gz, column: a2, condition: healthy, samples_per_revolution: 432.078}
      - {id: h80_a3, file: spectraquest_gfd/h30hz80.csv.gz, column: a3, condition: healthy, samples_per_revolution: 432.078}
      - {id: h80_a4, file: spectraquest_gfd/h30hz80.csv.gz, column: a4, condition: healthy, samples_per_revolution: 432.078}
      - {id: h90_a1, file: spectraquest_gfd/h30hz90.csv.gz, column: a1, condition: healthy, samples_per_revolution: 432.039}
      - {id: h90_a2, file: spectraquest_gfd/h30hz90.csv.gz, column: a2, condition: healthy, samples_per_revolution: 432.039}
      - {id: h90_a3, file: spectraquest_gfd/h30hz90.csv.gz, column: a3, condition: healthy, samples_per_revolution: 432.039}
      - {id: h90_a4, file: spectraquest_gfd/h30hz90.csv.gz, column: a4, condition: healthy, samples_per_revolution: 432.039}
      - {id: b00_a1, file: spectraquest_gfd/b30hz0.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 430.155}
      - {id: b00_a2, file: spectraquest_gfd/b30hz0.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 430.155}
      - {id: b00_a3, file: spectraquest_gfd/b30hz0.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 430.155}
      - {id: b00_a4, file: spectraquest_gfd/b30hz0.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 430.155}
      - {id: b10_a1, file: spectraquest_gfd/b30hz10.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 430.165}
      - {id: b10_a2, file: spectraquest_gfd/b30hz10.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 430.165}
      - {id: b10_a3, file: spectraquest_gfd/b30hz10.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 430.165}
      - {id: b10_a4, file: spectraquest_gfd/b30hz10.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 430.165}
      - {id: b20_a1, file: spectraquest_gfd/b30hz20.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 430.326}
      - {id: b20_a2, file: spectraquest_gfd/b30hz20.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 430.326}
      - {id: b20_a3, file: spectraquest_gfd/b30hz20.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 430.326}
      - {id: b20_a4, file: spectraquest_gfd/b30hz20.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 430.326}
      - {id: b30_a1, file: spectraquest_gfd/b30hz30.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 430.633}
      - {id: b30_a2, file: spectraquest_gfd/b30hz30.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 430.633}
      - {id: b30_a3, file: spectraquest_gfd/b30hz30.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 430.633}
      - {id: b30_a4, file: spectraquest_gfd/b30hz30.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 430.633}
      - {id: b40_a1, file: spectraquest_gfd/b30hz40.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 431.069}
      - {id: b40_a2, file: spectraquest_gfd/b30hz40.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 431.069}
      - {id: b40_a3, file: spectraquest_gfd/b30hz40.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 431.069}
      - {id: b40_a4, file: spectraquest_gfd/b30hz40.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 431.069}
      - {id: b50_a1, file: spectraquest_gfd/b30hz50.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 431.335}
      - {id: b50_a2, file: spectraquest_gfd/b30hz50.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 431.335}
      - {id: b50_a3, file: spectraquest_gfd/b30hz50.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 431.335}
      - {id: b50_a4, file: spectraquest_gfd/b30hz50.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 431.335}
      - {id: b60_a1, file: spectraquest_gfd/b30hz60.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 431.609}
      - {id: b60_a2, file: spectraquest_gfd/b30hz60.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 431.609}
      - {id: b60_a3, file: spectraquest_gfd/b30hz60.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 431.609}
      - {id: b60_a4, file: spectraquest_gfd/b30hz60.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 431.609}
      - {id: b70_a1, file: spectraquest_gfd/b30hz70.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 431.780}
      - {id: b70_a2, file: spectraquest_gfd/b30hz70.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 431.780}
      - {id: b70_a3, file: spectraquest_gfd/b30hz70.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 431.780}
      - {id: b70_a4, file: spectraquest_gfd/b30hz70.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 431.780}
      - {id: b80_a1, file: spectraquest_gfd/b30hz80.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 432.072}
      - {id: b80_a2, file: spectraquest_gfd/b30hz80.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 432.072}
      - {id: b80_a3, file: spectraquest_gfd/b30hz80.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 432.072}
      - {id: b80_a4, file: spectraquest_gfd/b30hz80.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 432.072}
      - {id: b90_a1, file: spectraquest_gfd/b30hz90.csv.gz, column: a1, condition: unknown, group: broken, samples_per_revolution: 432.425}
      - {id: b90_a2, file: spectraquest_gfd/b30hz90.csv.gz, column: a2, condition: unknown, group: broken, samples_per_revolution: 432.425}
      - {id: b90_a3, file: spectraquest_gfd/b30hz90.csv.gz, column: a3, condition: unknown, group: broken, samples_per_revolution: 432.425}
      - {id: b90_a4, file: spectraquest_gfd/b30hz90.csv.gz, column: a4, condition: unknown, group: broken, samples_per_revolution: 432.425}
