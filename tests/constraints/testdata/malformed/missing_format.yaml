version: 1
frame: base
