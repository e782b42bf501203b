glassfuse:
  ros__parameters:
    preset: preset2
    speckle: {r_in: 10}
    circularity.threshold: 0.5
