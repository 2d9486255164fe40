format: tangent/render-truth
version: 1
# the true scene behind scene.yaml: true extrinsics, shapes, poses and boxes (base frame, metres)
frame: base
spec: moving_box.render.yaml
seed: 20261221
table:
  height: 0
  center: [0.55, 0]
  size: [0.8, 0.9]
  thickness: 0.04
cameras:
  - name: left
    T_base_camera: [[-0.9980525784828885, -0.03572480000883108, 0.051135010002801566, 0.5], [-0.06237828615518059, 0.5715968001412968, -0.8181601600448244, 0.8], [0, -0.8197565716312125, -0.5727121120313771, 0.6], [0, 0, 0, 1]]
    T_base_camera_written: [[-0.9978720583918642, -0.038240293681288916, 0.05281131526436887, 0.49883369240343295], [-0.0651949512137925, 0.5729148171616806, -0.8170178887960955, 0.7984041943225275], [0.0009866189816755855, -0.8187223535581318, -0.5741887619652776, 0.5996948265576163], [0, 0, 0, 1]]
    extrinsic_error: {translation_m: 0.0019999999999999398, rotation_rad: 0.0034906585039886483}
  - name: right
    T_base_camera: [[1, 0, 0, 0.55], [0, -0.5830450507061463, 0.8124398247544661, -0.85], [0, -0.8124398247544661, -0.5830450507061463, 0.65], [0, 0, 0, 1]]
    T_base_camera_written: [[0.9999946149430745, 0.0030229452356746542, 0.0012774533080390348, 0.5489047567796944], [0.0007208519359659393, -0.582077266483281, 0.8131331601993848, -0.8494008324853543], [0.0032016335421971897, -0.8131278605763388, -0.5820763110599914, 0.6515625109848472], [0, 0, 0, 1]]
    extrinsic_error: {translation_m: 0.0019999999999999792, rotation_rad: 0.0034906585039886683}
objects:
  - id: 1
    name: box
    role: obstacle
    margin: 0.01
    shape: box
    size: [0.12, 0.08, 0.08]
    colour: [40, 110, 210]
    T_base_object: [[1, 0, 0, 0.85], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
    box:
      center: [0.85, 0.05, 0.04]
      rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
      size: [0.12, 0.08, 0.08]
    surface_area: 0.051199999999999996
    visible_pixels: {left: 1602, right: 1190}
  - id: 2
    name: apple
    role: target
    margin: 0
    shape: sphere
    radius: 0.04
    colour: [210, 35, 35]
    T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
    box:
      center: [0.5, -0.2, 0.04]
      rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
      size: [0.08, 0.08, 0.08]
    surface_area: 0.02010619298297468
    visible_pixels: {left: 362, right: 613}
  - id: 3
    name: can
    role: obstacle
    margin: 0
    shape: cylinder
    radius: 0.033
    height: 0.12
    colour: [50, 170, 70]
    T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
    box:
      center: [0.7, 0.25, 0.06]
      rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
      size: [0.066, 0.066, 0.12]
    surface_area: 0.03172380261594973
    visible_pixels: {left: 1323, right: 530}
# per frame (t = frame index / frame_rate s): true poses, velocities (base frame), boxes and pixels
frames:
  - name: "000000"
    t: 0
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.85], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.85, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1602, right: 1190}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000001"
    t: 0.06666666666666667
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.83], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.83, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1586, right: 1183}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000002"
    t: 0.13333333333333333
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.8099999999999999], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.8099999999999999, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1555, right: 1169}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000003"
    t: 0.2
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.79], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.79, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1518, right: 1162}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000004"
    t: 0.26666666666666666
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.77], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.77, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1505, right: 1152}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000005"
    t: 0.3333333333333333
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.75], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.75, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1497, right: 1142}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000006"
    t: 0.4
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.73], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.73, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1490, right: 1132}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000007"
    t: 0.4666666666666667
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.71], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.71, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1485, right: 1124}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000008"
    t: 0.5333333333333333
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.69], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.69, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1494, right: 1114}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000009"
    t: 0.6
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.6699999999999999], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.6699999999999999, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1506, right: 1102}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000010"
    t: 0.6666666666666666
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.65], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.65, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1514, right: 1096}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000011"
    t: 0.7333333333333333
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.63], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.63, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1500, right: 1083}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000012"
    t: 0.8
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.61], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.61, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1481, right: 1091}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000013"
    t: 0.8666666666666667
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.59], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.59, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1480, right: 1066}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000014"
    t: 0.9333333333333333
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.5700000000000001], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5700000000000001, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1473, right: 1073}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000015"
    t: 1
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.55], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.55, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1473, right: 1079}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000016"
    t: 1.0666666666666667
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.53], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.53, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1471, right: 1073}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
  - name: "000017"
    t: 1.1333333333333333
    objects:
      - id: 1
        T_base_object: [[1, 0, 0, 0.51], [0, 1, 0, 0.05], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [-0.3, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.51, 0.05, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.12, 0.08, 0.08]
        visible_pixels: {left: 1472, right: 1066}
      - id: 2
        T_base_object: [[1, 0, 0, 0.5], [0, 1, 0, -0.2], [0, 0, 1, 0.04], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.5, -0.2, 0.04]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.08, 0.08, 0.08]
        visible_pixels: {left: 362, right: 613}
      - id: 3
        T_base_object: [[1, 0, 0, 0.7], [0, 1, 0, 0.25], [0, 0, 1, 0.06], [0, 0, 0, 1]]
        velocity: [0, 0, 0]
        angular_velocity: [0, 0, 0]
        box:
          center: [0.7, 0.25, 0.06]
          rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
          size: [0.066, 0.066, 0.12]
        visible_pixels: {left: 1323, right: 530}
