world:
  collision_objects:
    - id: shelf
      primitives:
        - type: box
          dimensions: [0.3, 0.6, 0.02]
      primitive_poses:
        - position: [0, 0, 0.3]
          orientation: [0, 0, 0, 1]
    - id: funnel
      primitives:
        - type: cone
          dimensions: [0.1, 0.05]
      primitive_poses:
        - position: [0, 0, 0.5]
