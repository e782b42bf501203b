format: glassfuse-map
version: 1
frame_id: world
panes: []
