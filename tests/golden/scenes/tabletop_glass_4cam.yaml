format: tangent/constraints
version: 1
frame: base
source:
  scene: data/scenes/tabletop_glass_4cam
margin: 0.02
planes:
  - name: table
    normal: [-5.592992071615721e-05, 0.0005363145910050328, 0.9999998546192412]
    offset: 0.0004482408039223705
boxes:
  - name: jar
    id: 1
    center: [0.727147389499591, -0.2870029818801481, 0.08575783910722964]
    rotation: [[0.980492152994368, -0.19655780176700077, -0.0004104643637112826], [0.19655321467045295, 0.9804799136297886, -0.005096348813960261], [0.001404179183789489, 0.004916251930814797, 0.9999869292884648]]
    size: [0.09150598874696109, 0.09872834655008111, 0.17069890036816304]
    velocity: [0, 0, 0]
    angular_velocity: [0, 0, 0]
    points: 27
    views: 4
    source:
      method: hull
      views: [base_low, far_top, left, right]
      valid_depth_share: 0.8959847036328872
      consistent_depth_share: 0.0015296367112810707
      conservative: false
  - name: glass_box
    id: 2
    center: [0.6352954660791175, 0.02877909887444895, 0.0639277898421914]
    rotation: [[0.9781732632367374, -0.20779091404735817, -5.592992071448352e-05], [0.20779091382987702, 0.9781731178561411, 0.0005363145910039367], [-5.673215415491001e-05, -0.000536230322939492, 0.9999998546192415]]
    size: [0.14517290505020355, 0.10992291425757209, 0.12723558169220422]
    velocity: [0, 0, 0]
    angular_velocity: [0, 0, 0]
    points: 87
    views: 4
    source:
      method: hull
      views: [base_low, far_top, left, right]
      valid_depth_share: 0.9588416949324153
      consistent_depth_share: 0.004455019490710272
      conservative: false
  - name: black_box
    id: 3
    center: [0.3794220521956201, 0.06638630909556784, 0.07255771589846978]
    rotation: [[0.9997281855634307, 0.023213490563173955, -0.0021653743150209515], [-0.023212273967212926, 0.9997303875386063, 0.0005852940962073339], [0.0021783772221009023, -0.0005348717429805028, 0.999997484289284]]
    size: [0.12421458748743734, 0.120546428993455, 0.1461387969933502]
    velocity: [0, 0, 0]
    angular_velocity: [0, 0, 0]
    points: 0
    views: 4
    source:
      method: hull
      views: [base_low, far_top, left, right]
      valid_depth_share: 0
      consistent_depth_share: 0
      conservative: false
  - name: tea_box
    id: 5
    center: [0.7590079611356685, 0.2808446681145555, 0.09156713834371265]
    rotation: [[0.8275812607355095, -0.561345930555543, -5.592992071618008e-05], [0.5613458755267777, 0.8275811261717699, 0.0005363145910048939], [-0.0002547714663851397, -0.0004752399356873216, 0.9999998546192411]]
    size: [0.16580034330155458, 0.09050497539971515, 0.20768688393825377]
    velocity: [0, 0, 0]
    angular_velocity: [0, 0, 0]
    points: 33999
    views: 4
    source:
      method: points+silhouette
      views: [base_low, far_top, left, right]
      valid_depth_share: 0.9703713423435245
      consistent_depth_share: 0.9029261251804225
      conservative: false
  - name: can
    id: 6
    center: [0.4412676090137118, 0.30986866812963076, 0.06128265224440413]
    rotation: [[0.9971657664423301, -0.07523583658951605, -5.5929920716148585e-05], [0.07523585579803949, 0.9971656223361274, 0.00053631459100505], [1.542131726869943e-05, -0.0005390024856435514, 0.9999998546192412]]
    size: [0.0712216440899773, 0.06947821327267588, 0.1270807490935138]
    velocity: [0, 0, 0]
    angular_velocity: [0, 0, 0]
    points: 11779
    views: 4
    source:
      method: points+silhouette
      views: [base_low, far_top, left, right]
      valid_depth_share: 0.9630324909747292
      consistent_depth_share: 0.8554512635379061
      conservative: false
