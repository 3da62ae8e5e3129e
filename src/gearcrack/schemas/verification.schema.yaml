$schema: "https://json-schema.org/draft/2020-12/schema"
title: gearcrack stiffness verification (config/verification.yaml)
type: object
additionalProperties: false
required: [fe, iso6336]
properties:
  fe:
    type: object
    additionalProperties: false
    required: [gears, crack_levels_percent, contact_positions, element_size_modules]
    properties:
      gears:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
        additionalProperties: {type: string, pattern: "\\.ya?ml$"}
      crack_angle_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, default: 45}
      crack_levels_percent:
        type: array
        minItems: 1
        items: {type: number, minimum: 0, maximum: 80}
      contact_positions: {type: integer, minimum: 2}
      plane: {enum: [stress, strain], default: stress}
      element_size_modules: {type: number, exclusiveMinimum: 0, maximum: 0.5}
      convergence_gear: {type: string}
      convergence_element_sizes_modules:
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0, maximum: 0.5}
        default: [0.1, 0.05, 0.025]
      convergence_crack_levels_percent:
        type: array
        items: {type: number, minimum: 0, maximum: 80}
        default: [0]
  iso6336:
    type: object
    additionalProperties: false
    required: [gearbox, pairs]
    properties:
      gearbox: {type: string, pattern: "\\.ya?ml$"}
      pairs:
        type: array
        minItems: 1
        items:
          type: array
          items: {type: integer, minimum: 5}
          minItems: 2
          maxItems: 2
  # --- issue 24: crack verification (snakemake -j2 crack_verification) --------------------
  sif:
    description: the edge-cracked strip against the handbook, and the tooth's energy check
    type: object
    additionalProperties: false
    required: [width_m, half_length_m, a_over_w, shear_a_over_w, element_sizes_of_width, tooth]
    properties:
      width_m: {type: number, exclusiveMinimum: 0}
      half_length_m: {type: number, exclusiveMinimum: 0}
      youngs_modulus_pa: {type: number, exclusiveMinimum: 0, default: 2.068e11}
      poisson_ratio: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, default: 0.3}
      plane: {enum: [stress, strain], default: stress}
      a_over_w:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, maximum: 0.8}
      shear_a_over_w:
        description: >-
          deep cracks at which the strip in shear is set against the handbook's deep-crack
          limit K_II sqrt(b) / Q (the crack rule's closed-crack factor)
        type: array
        minItems: 1
        items: {type: number, minimum: 0.85, exclusiveMaximum: 1}
      element_sizes_of_width:
        description: element sizes along the crack in units of W, coarse to fine (the last is the table's)
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0, maximum: 0.2}
      tooth:
        type: object
        additionalProperties: false
        required: [gear, levels_percent, contact_positions]
        properties:
          gear: {type: string, pattern: "\\.ya?ml$"}
          crack_angle_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, default: 45}
          levels_percent:
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 80}
          contact_positions:
            type: array
            minItems: 1
            items: {type: number, minimum: 0, maximum: 1}
          element_size_modules: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05}
  crack_path:
    description: crack paths by the maximum tangential stress criterion
    type: object
    additionalProperties: false
    required: [gearbox, backup_ratios, solid]
    properties:
      gearbox: {type: string, pattern: "\\.ya?ml$"}
      backup_ratios:
        description: "backup ratio: expected outcome (tooth, rim or either), Lewicki & Ballarini 1997"
        type: object
        minProperties: 1
        additionalProperties: {enum: [tooth, rim, either]}
      solid:
        description: "name: gearbox file of solid pinions whose path is set beside the configured crack"
        type: object
        additionalProperties: {type: string, pattern: "\\.ya?ml$"}
      crack_angle_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, default: 45}
      straight_level_percent: {type: number, exclusiveMinimum: 0, maximum: 80, default: 50}
      element_size_modules: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05}
      initial_length_of_height: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05}
      step_of_height: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.08}
      max_steps: {type: integer, minimum: 1, default: 25}
