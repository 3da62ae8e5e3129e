$schema: "https://json-schema.org/draft/2020-12/schema"
title: gearcrack workflow configuration (config/config.yaml)
type: object
additionalProperties: false
required: [studies, study_settings]
properties:
  studies:
    description: >-
      names of the studies to build; each must be a key of study_settings (none: a run of
      sweeps only, whose base studies need only be defined)
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
  study_settings:
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties: {$ref: "#/$defs/study"}
  sweeps:
    description: names of the sweeps to build; each must be a key of sweep_settings
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
    default: []
  sweep_settings:
    type: object
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties: {$ref: "#/$defs/sweep"}
    default: {}
  measurements:
    description: >-
      names of the measurements to analyse (each a key of measurement_settings): measured
      records through the indicators, a verdict, optionally the crack level estimated
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
    default: []
  measurement_settings:
    type: object
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties: {$ref: "#/$defs/measurement"}
    default: {}
  limits:
    description: >-
      refuse, before any job runs, a configuration whose estimated job memory or total output
      exceeds these (gearcrack.study.resources); GB are 10^9 bytes
    type: object
    additionalProperties: false
    default: {}
    properties:
      job_memory_fraction:
        description: largest estimated peak of one job, as a fraction of this machine's memory
        type: number
        exclusiveMinimum: 0
        default: 0.5
      job_memory_gb:
        description: largest estimated peak of one job [GB] (e.g. a cluster node's); overrides
        type: ["number", "null"]
        exclusiveMinimum: 0
        default: null
      output_disk_fraction:
        description: largest total output, as a fraction of the free disk space under results/
        type: number
        exclusiveMinimum: 0
        default: 0.5
      output_gb:
        description: largest total output [GB]; overrides output_disk_fraction
        type: ["number", "null"]
        exclusiveMinimum: 0
        default: null
$defs:
  sweep:
    description: >-
      a grid of studies from one base study; keys are dotted paths into the base study's
      settings (crack.angle_deg) or, with a gearbox. prefix, into its gearbox file
      (gearbox.operation.input_speed_hz)
    type: object
    additionalProperties: false
    required: [study]
    properties:
      study: {description: the base study (a key of study_settings), type: string}
      grid:
        description: "KEY: [values]; the points are the Cartesian product of the axes"
        type: object
        additionalProperties: {type: array, minItems: 1}
        default: {}
      zip:
        description: "KEY: [values]; these keys vary together (equal lengths), one more axis"
        type: object
        additionalProperties: {type: array, minItems: 1}
        default: {}
      overrides:
        description: "KEY: value applied to every point"
        type: object
        default: {}
      outputs:
        description: >-
          data: each point's stiffness, signals, indicators and detection table; full: each
          point is a complete study (figures, report, noise campaign)
        enum: [data, full]
        default: data
  measurement:
    description: >-
      measured vibration records of one gearbox (gearcrack.study.measurement_settings); the
      rate and speed by one of: sample_rate_hz with shaft_speed_hz (constant speed),
      sample_rate_hz with tacho (varying speed), samples_per_revolution alone (rate unknown)
    type: object
    additionalProperties: false
    required: [records, monitored_teeth, units]
    properties:
      data_dir:
        description: >-
          folder the records' file paths start from (a relative one from the config
          directory); null: the environment variable GEARCRACK_DATA_DIR where it is set,
          else the config directory
        type: ["string", "null"]
        default: null
      records:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/measured_record"}
      sample_rate_hz: {type: ["number", "null"], exclusiveMinimum: 0, default: null}
      shaft_speed_hz:
        description: speed of the monitored shaft [Hz] (constant speed)
        type: ["number", "null"]
        exclusiveMinimum: 0
        default: null
      samples_per_revolution:
        description: samples per revolution of the monitored shaft (rate unknown)
        type: ["number", "null"]
        exclusiveMinimum: 2
        default: null
      tacho:
        description: a tachometer column of every record's file (varying speed)
        type: ["object", "null"]
        additionalProperties: false
        required: [column, pulses_per_revolution]
        properties:
          column: {type: ["string", "integer"]}
          pulses_per_revolution: {type: integer, minimum: 1}
        default: null
      monitored_teeth:
        description: teeth of the gear on the monitored shaft (its mesh order)
        type: integer
        minimum: 2
      units:
        description: >-
          units of the samples: m, m s-2, g (converted to m s-2), V (divided by
          sensitivity_v_per_unit to sensor_units), or 1 (scale unknown: as recorded)
        enum: [m, "m s-2", g, V, "1"]
      sensitivity_v_per_unit:
        description: sensor sensitivity [V per sensor_units] for units V
        type: ["number", "null"]
        exclusiveMinimum: 0
        default: null
      sensor_units:
        description: what a volt measures, for units V
        enum: [m, "m s-2", g]
        default: "m s-2"
      analysis:
        type: object
        additionalProperties: false
        default: {}
        properties:
          segment_revolutions:
            description: >-
              revolutions per segment: each record's TSA and indicators are computed per segment
              and averaged; the healthy segments give the baseline spread; null: a record is one
              segment
            type: ["integer", "null"]
            minimum: 1
            default: null
          tsa_method:
            description: >-
              resampling of the time synchronous average; null: fourier at constant speed,
              cubic with a tachometer
            enum: [fourier, cubic, linear, null]
            default: null
          tsa_samples_per_revolution:
            description: "samples of the averaged revolution; null: the record's, rounded up"
            type: ["integer", "null"]
            minimum: 8
            default: null
          n_mesh_harmonics:
            description: >-
              mesh harmonics removed from the residual and counted by SER; null: all whose SER
              sidebands lie below the Nyquist order
            type: ["integer", "null"]
            minimum: 1
            default: null
          n_shaft_orders: {type: integer, minimum: 0, default: 10}
          ser_sidebands:
            description: SER's sidebands on each side of a mesh harmonic (Hanna et al. 2011)
            type: integer
            minimum: 1
            default: 6
          threshold_sigma: {type: number, exclusiveMinimum: 0, default: 3}
          std_ddof: {type: integer, minimum: 0, default: 1}
          false_alarm:
            description: >-
              probability that a healthy record is called faulty, nominal (Bonferroni over the
              indicators; gearcrack.signals.diagnosis)
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.02
      estimate:
        description: >-
          the crack level that best explains each record, with its uncertainty, from a study
          of this gearbox (gearcrack.study.estimation); null: none
        type: ["object", "null"]
        additionalProperties: false
        required: [study, signal_variable]
        default: null
        properties:
          study: {description: a key of study_settings, type: string}
          signal_variable:
            description: the simulated signal the sensor sees (e.g. y1_acceleration)
            type: string
          realizations:
            description: Monte Carlo records per crack level
            type: integer
            minimum: 10
            default: 100
          seed: {type: integer, minimum: 0, default: 20260117}
          features:
            description: "SIGNAL:INDICATOR pairs compared (dimensionless, no baseline needed)"
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string, pattern: "^[a-z_]+:[a-z0-9_]+$"}
            default: ["tsa:er", "tsa:fm0", "tsa:ser", "tsa_residual:kurtosis", "tsa_difference:kurtosis"]
          level_step_percent:
            description: spacing of the crack levels the posterior is evaluated on
            type: number
            exclusiveMinimum: 0
            default: 0.1
          outlier_probability:
            description: >-
              a record whose best-fitting level leaves a chi-square tail probability below this
              is reported as outside what the study explains
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 1.0e-3
  measured_record:
    type: object
    additionalProperties: false
    required: [id, file, column, condition]
    properties:
      id: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
      file: {description: path from data_dir, type: string, minLength: 1}
      column:
        description: CSV header name; WAV channel or NumPy column index; NetCDF or MATLAB variable
        type: ["string", "integer"]
      condition: {enum: [healthy, unknown]}
      sensor:
        description: "records are compared with the healthy records of their sensor; null: the column"
        type: ["string", "null"]
        default: null
      group:
        description: a label of known condition (e.g. broken) for the report's separation table
        type: ["string", "null"]
        default: null
      time_h:
        description: when recorded [h]; the records with a time form a tracked sequence
        type: ["number", "null"]
        default: null
      samples_per_revolution:
        description: this record's own samples per revolution (overrides the measurement's)
        type: ["number", "null"]
        exclusiveMinimum: 2
        default: null
      shaft_speed_hz:
        description: this record's own shaft speed [Hz] (overrides the measurement's)
        type: ["number", "null"]
        exclusiveMinimum: 0
        default: null
  positive: {type: number, exclusiveMinimum: 0}
  fault_levels:
    description: >-
      the study's fault levels, percent of the sizes given (100 %); the healthy 0 % is added.
      The default holds the analysis's default baseline (0.1 ... 0.9 %) and 5 ... 100 % in 5 %
      steps
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0, maximum: 100}
    default: &fault_levels [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50,
      55, 60, 65, 70, 75, 80, 85, 90, 95, 100]
  study:
    type: object
    additionalProperties: false
    required: [gearbox, crack, stiffness, fourier, dynamics, record]
    properties:
      also_analyse:
        description: >-
          further signals of signals.nc (e.g. y1_acceleration) whose chapter-5 indicators and
          detection table are written to results/{study}/by_signal/{variable}/
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
        default: []
      gearbox:
        description: path of the gearbox file, relative to the workflow root
        type: string
        pattern: "\\.ya?ml$"
      crack:
        type: object
        additionalProperties: false
        required: [angle_deg, q1_step_m, q2_step_m, q2_max_fraction]
        properties:
          angle_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90}
          q1_step_m: {$ref: "#/$defs/positive"}
          q2_step_m: {$ref: "#/$defs/positive"}
          q2_max_fraction: {type: number, minimum: 0, maximum: 1}
          extra_levels_percent:
            description: >-
              levels added to the grid, percent of the full crack; the default is the
              frequency-domain baseline of section 5.3, analysis.baseline_levels_percent's
              default
            type: array
            items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 100}
            default: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
          sample_cracks_m:
            description: "[q1, q2] pairs in m for Figures 3.7 and 3.12"
            type: array
            items:
              type: array
              items: {type: number, minimum: 0}
              minItems: 2
              maxItems: 2
            default: []
          cracked_tooth: {type: integer, minimum: 0, default: 0}
      fault:
        description: >-
          the faulty pinion tooth's fault (gearcrack.mechanics.faults; the tooth is
          crack.cracked_tooth): crack (the crack section, the default), or a spall, pitting, a
          chipped corner or a broken tip, each with its own sizes (at 100 %) and levels
        type: object
        additionalProperties: false
        default: {}
        properties:
          kind:
            enum: [crack, spall, pitting, chipping, breakage]
            default: crack
          spall:
            description: a rectangular spall of the loaded flank (Chaari et al. 2008)
            type: object
            additionalProperties: false
            default: {}
            properties:
              start_m:
                description: from the start of the active profile along the flank
                type: number
                minimum: 0
                default: 1.0e-3
              length_m:
                description: along the profile at 100 % (the level grows it)
                $ref: "#/$defs/positive"
                default: 2.0e-3
              width_m: {description: across the face, $ref: "#/$defs/positive", default: 8.0e-3}
              depth_m: {$ref: "#/$defs/positive", default: 2.0e-4}
              levels_percent: {$ref: "#/$defs/fault_levels", default: *fault_levels}
          pitting:
            description: circular pits at seeded positions of a flank band (Liang et al. 2016)
            type: object
            additionalProperties: false
            default: {}
            properties:
              count: {description: pits at 100 %, type: integer, minimum: 1, default: 20}
              radius_m: {$ref: "#/$defs/positive", default: 3.0e-4}
              depth_m: {$ref: "#/$defs/positive", default: 1.5e-4}
              band_start_m:
                description: the band's start along the flank from the start of the active profile
                type: number
                minimum: 0
                default: 0.5e-3
              band_length_m: {$ref: "#/$defs/positive", default: 3.0e-3}
              case_depth_m:
                description: depth of the case-hardened layer, which no pit may pass
                $ref: "#/$defs/positive"
                default: 5.0e-4
              seed: {type: integer, minimum: 0, default: 20261219}
              levels_percent: {$ref: "#/$defs/fault_levels", default: *fault_levels}
          chipping:
            description: a corner chip at the tip, through the thickness (Liang et al. 2014)
            type: object
            additionalProperties: false
            default: {}
            properties:
              length_m:
                description: across the face at the tip, at 100 %
                $ref: "#/$defs/positive"
                default: 6.0e-3
              height_m:
                description: down the profile from the tip, at 100 %
                $ref: "#/$defs/positive"
                default: 2.0e-3
              levels_percent: {$ref: "#/$defs/fault_levels", default: *fault_levels}
          breakage:
            description: the tooth missing above r_a - tip_loss_m (Chaari et al. 2008)
            type: object
            additionalProperties: false
            default: {}
            properties:
              tip_loss_m: {description: at 100 %, $ref: "#/$defs/positive", default: 1.5e-3}
              levels_percent: {$ref: "#/$defs/fault_levels", default: *fault_levels}
      stiffness:
        type: object
        additionalProperties: false
        properties:
          model:
            description: >-
              thesis: the thesis's cantilever on the base circle (rigid body); fillet_foundation:
              the rack-generated profile with its root fillet on a flexible gear body
              (gearcrack.mechanics.fillet_stiffness)
            enum: [thesis, fillet_foundation]
            default: fillet_foundation
          samples_per_mesh: {type: integer, minimum: 8, default: 200}
          quadrature_nodes: {type: integer, minimum: 4, maximum: 400, default: 48}
          min_section_fraction: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0}
          # --- issue 24: fillet_foundation's rules (gearcrack.mechanics.crack_rules) ---------
          crack_section_rule:
            description: >-
              fillet_foundation only: what a crack takes from the tooth.  tian: the thesis's
              section rule (every section above the crack's start loses what lies beyond the
              line from the crack tip parallel to the centre line); compliance: whole sections
              plus the crack's own compliance from its stress intensity factor, by the
              energy-release rate: the section through the crack tip as the handbook's
              edge-cracked strip, a closed crack releasing only its sliding mode; fe_energy:
              the same energy release with the stress intensity factors of our finite elements
              of the tooth itself (a table per gearbox, about 30 s; the verification extra)
            enum: [tian, compliance, fe_energy]
            default: compliance
          reading_point:
            description: >-
              fillet_foundation only: where the tooth's deflection is read.  contact: at the
              contact (the thesis); centre_line: where the line of action crosses the tooth's
              centre line, as the fillet-foundation formula and the FE reference read it
            enum: [contact, centre_line]
            default: centre_line
          shear:
            description: >-
              fillet_foundation only: shear energy of a section.  uniform: 1.2 V^2/(G A) (thesis
              eq 3.14); tapered: with the shear force the tapered section itself carries,
              V + M (dw/dy)/w (Resal's effect)
            enum: [uniform, tapered]
            default: tapered
          # --- end issue 24 -------------------------------------------------------------------
      fourier:
        type: object
        additionalProperties: false
        required: [mesh_harmonics, shaft_harmonics]
        properties:
          mesh_harmonics: {type: integer, minimum: 1}
          shaft_harmonics: {type: integer, minimum: 1}
          max_sweeps: {type: integer, minimum: 1, default: 20}
          tolerance: {type: number, exclusiveMinimum: 0, default: 1.0e-3}
      dynamics:
        type: object
        additionalProperties: false
        required: [stiffness_model, mesh_force_sign, torque, method]
        properties:
          stiffness_model: {enum: [fourier, interpolate]}
          mesh_force_sign: {enum: [printed, newton]}
          torque: {enum: [as_printed, balanced]}
          method: {enum: [periodic, settle, bdf, bdf_absolute]}
          steps_per_sample: {type: integer, minimum: 1, default: 64}
          levels_per_job:
            description: >-
              crack levels simulated by one job (fewer jobs, less start-up cost); how the work
              is split, not what is computed: it changes no number and no settings hash
            type: integer
            minimum: 1
            default: 12
          settling_time_s: {type: number, minimum: 0, default: 0.2}
          rtol: {type: number, exclusiveMinimum: 0, default: 1.0e-8}
          atol: {type: number, exclusiveMinimum: 0, default: 1.0e-14}
          friction:
            description: >-
              sliding friction on each tooth pair: the 8-DOF model with x1, x2 perpendicular to
              the line of action (gearcrack.dynamics.friction, modelling note 33); off (0) unless
              given, and then no result changes
            type: object
            additionalProperties: false
            properties:
              coefficient:
                description: >-
                  Coulomb friction coefficient mu of the tooth flanks, the same on every pair;
                  above 0 the simulation adds x1, x2, friction_force and friction_power_loss to
                  signals.nc and the power balance per revolution
                type: number
                minimum: 0
                exclusiveMaximum: 1
                default: 0
      record:
        type: object
        additionalProperties: false
        required: [sample_rate_hz, duration_s]
        properties:
          sample_rate_hz: {$ref: "#/$defs/positive"}
          duration_s: {$ref: "#/$defs/positive"}
          whole_revolutions:
            description: >-
              shorten duration_s to the longest record of whole shaft revolutions with a whole
              number of samples (exact synchronous averaging, shaft orders on FFT bins)
            type: boolean
            default: false
      # --- issue 24: fatigue crack growth (results/{study}/sif.nc, growth.nc) ---------------
      growth:
        description: >-
          how long each crack level takes to grow by Paris' law (gearcrack.mechanics.growth);
          the material constants are in the gearbox file
        type: object
        additionalProperties: false
        default: {}
        properties:
          load_factor:
            description: >-
              multiplies the simulated mesh force on the cracked tooth (an application factor;
              1: the simulated load as it is)
            type: number
            exclusiveMinimum: 0
            default: 1.0
          initial_crack_length_m:
            description: >-
              growth starts at the first crack level at least this long [m]: Paris' law
              describes long cracks, not their initiation
            type: number
            exclusiveMinimum: 0
            default: 1.0e-4
          sif_crack_lengths:
            description: crack lengths of the finite-element SIF table (sif.nc)
            type: integer
            minimum: 3
            default: 8
          sif_contact_positions:
            description: contact positions of the SIF table, start to end of contact
            type: integer
            minimum: 3
            default: 7
          element_size_modules:
            description: element size of the SIF table's finite elements, in modules
            type: number
            exclusiveMinimum: 0
            maximum: 0.5
            default: 0.05
      # --- end issue 24 ---------------------------------------------------------------------
      analysis:
        description: chapter-5 residuals, indicators and detection (gearcrack.signals.analysis)
        type: object
        additionalProperties: false
        default: {}
        properties:
          signal_variable: {type: string, default: y1}
          n_mesh_harmonics: {type: integer, minimum: 0, default: 8}
          n_shaft_harmonics: {type: integer, minimum: 0, default: 10}
          method1_variant: {enum: [two_sided, thesis], default: two_sided}
          remove_mean: {type: boolean, default: false}
          baseline_levels_percent:
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, minimum: 0, exclusiveMaximum: 100}
            default: [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
          threshold_sigma: {type: number, exclusiveMinimum: 0, default: 3}
          std_ddof: {type: integer, minimum: 0, default: 1}
          detection:
            type: object
            additionalProperties: false
            default: {}
            properties:
              change_percent: {type: number, exclusiveMinimum: 0, default: 10}
              fgp_percent: {type: number, exclusiveMinimum: 0, default: 1}
              frequency_fgp_percent: {type: number, exclusiveMinimum: 0, default: 1}
      noise:
        description: >-
          beyond the thesis: indicators under measurement noise, Monte Carlo detection
          statistics and synchronous averaging (gearcrack.signals.noise_study)
        type: object
        additionalProperties: false
        default: {}
        properties:
          snr_db:
            description: SNRs [dB] against the healthy signal's AC RMS; .inf means no noise
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number}
            default: [40, 20, 10, 0]
          realizations:
            description: campaigns per SNR (>= 2/false_alarm - 1 for two-sided quantiles)
            type: integer
            minimum: 1
            default: 100
          seed: {type: integer, minimum: 0, default: 20261214}
          noise_model: {enum: [white, bandlimited], default: white}
          band_hz:
            description: "[f_lo, f_hi] of the bandlimited noise model"
            type: ["array", "null"]
            items: {type: number, minimum: 0}
            minItems: 2
            maxItems: 2
            default: null
          method2_reference: {enum: [record, synchronous], default: record}
          reference_records: {type: integer, minimum: 1, default: 1}
          tsa_method: {enum: [fourier, cubic, linear], default: fourier}
          false_alarm: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.02}
          required_probability:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.9
          threshold: {enum: [quantile, gaussian], default: quantile}
          rising_indicators:
            description: >-
              indicators tested one-sided (up), the others in both tails; names from the
              indicator catalogue (gearcrack.signals.catalogue); null: the catalogue's detection
              direction of each indicator (up for the exceedance counts FGP, FGP1, frequency FGP)
            type: ["array", "null"]
            uniqueItems: true
            items: {type: string}
            default: null
          example_levels_percent:
            type: array
            minItems: 1
            items: {type: number, minimum: 0, maximum: 100}
            default: [0, 20, 40, 60, 80]
          figure_snr_db: {type: number, default: 20}
      validation:
        description: compare this study's numbers with the thesis's (validation.csv/.md)
        type: object
        additionalProperties: false
        default: {}
        properties:
          against_thesis: {type: boolean, default: false}
          companion:
            description: a study set beside this one in the table (e.g. thesis_ode15s)
            type: ["string", "null"]
            default: null
          stiffness_companion:
            description: >-
              the same gearbox with the other stiffness model (e.g. thesis_fillet_foundation):
              validation.md gets a section comparing the two (gearcrack.study.model_comparison)
            type: ["string", "null"]
            default: null
