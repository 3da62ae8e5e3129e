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
