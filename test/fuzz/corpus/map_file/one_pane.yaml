format: glassfuse-map
version: 1
frame_id: world
stamp_ns: 5
revision: 3
panes:
  - id: 4
    confirmed: true
    observations: 7
    confidence: 1
    first_seen_ns: 1
    last_seen_ns: 2
    normal: [0, 0, 1]
    offset: 2
    polygon:
      - [-0.5, -0.5, 2]
      - [0.5, -0.5, 2]
      - [0.5, 0.5, 2]
      - [-0.5, 0.5, 2]
