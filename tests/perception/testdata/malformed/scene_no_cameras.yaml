format: tangent/scene
version: 1
frame: base
cameras: []
frames: ["0"]
