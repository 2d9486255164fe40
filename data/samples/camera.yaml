format: tangent/camera
version: 1
name: wrist
width: 640
height: 480
K: [604.5, 0, 319.2, 0, 604.1, 241.7, 0, 0, 1]
distortion: {model: plumb_bob, coeffs: [0.081, -0.187, 0.0007, -0.0004, 0.09]}
