$schema: "https://json-schema.org/draft/2020-12/schema"
title: fault verification and identification (config/faults.yaml)
type: object
additionalProperties: false
required: [fault_verification, identification]
properties:
  fault_verification:
    type: object
    additionalProperties: false
    required: [gears, levels_percent, contact_positions, plane, element_size_modules]
    properties:
      gears:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          required: [gearbox]
          properties:
            gearbox: {type: string, pattern: "\\.ya?ml$"}
            fault:
              description: each kind's sizes, as the study settings' fault section
              type: object
              default: {}
      levels_percent:
        type: array
        minItems: 4
        uniqueItems: true
        items: {type: number, minimum: 0, maximum: 100}
      contact_positions: {type: integer, minimum: 10}
      plane: {enum: [stress, strain]}
      element_size_modules: {type: number, exclusiveMinimum: 0}
      convergence_gear: {type: string}
      convergence_element_sizes_modules:
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0}
  identification:
    type: object
    additionalProperties: false
    required: [sweep]
    properties:
      sweep: {type: string}
      snr_db:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number}
        default: [20, 10, 0]
      realizations: {description: test campaigns, type: integer, minimum: 2, default: 40}
      training_realizations: {type: integer, minimum: 2, default: 100}
      smallest_level_percent:
        description: levels below this percent of a kind's largest are left out (not healthy)
        type: number
        minimum: 0
        exclusiveMaximum: 100
        default: 5
      train_seed: {type: integer, minimum: 0, default: 1}
      test_seed: {type: integer, minimum: 0, default: 2}
      trees: {type: integer, minimum: 1, default: 200}
      importance_snr_db: {type: number, default: 20}
      top_indicators: {type: integer, minimum: 1, default: 5}
      profile_teeth:
        description: >-
          tooth periods of the tooth energy profile, centred on the most energetic
          (gearcrack.signals.tooth_profile); at most the teeth of the averaged shaft's gear
        type: integer
        minimum: 1
        default: 3
      profile_bins_per_tooth:
        description: bins per tooth period of the tooth energy profile
        type: integer
        minimum: 1
        default: 8
