%YAML:1.0
---
cameras:
   -
      name: cam0
      image_width: 32
      image_height: 24
      K: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 32.0, 0.0, 15.5, 0.0, 32.0, 11.5, 0.0, 0.0, 1.0 ]
      dist: !!opencv-matrix
         rows: 1
         cols: 5
         dt: d
         data: [ 0.0, 0.0, 0.0, 0.0, 0.0 ]
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 0.0, 1.0, -0.0, 0.31622776601683794, -0.0, -0.9486832980505138, -0.9486832980505138, 0.0, -0.31622776601683794 ]
      t: !!opencv-matrix
         rows: 3
         cols: 1
         dt: d
         data: [ -0.0, 0.4743416490252568, 3.320391543176798 ]
   -
      name: cam1
      image_width: 32
      image_height: 24
      K: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 32.0, 0.0, 15.5, 0.0, 32.0, 11.5, 0.0, 0.0, 1.0 ]
      dist: !!opencv-matrix
         rows: 1
         cols: 5
         dt: d
         data: [ 0.0, 0.0, 0.0, 0.0, 0.0 ]
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ -0.8660254037844387, -0.49999999999999983, 0.0, -0.15811388300841892, 0.2738612787525831, -0.9486832980505138, 0.4743416490252567, -0.8215838362577492, -0.31622776601683794 ]
      t: !!opencv-matrix
         rows: 3
         cols: 1
         dt: d
         data: [ -0.0, 0.4743416490252568, 3.320391543176798 ]
   -
      name: cam2
      image_width: 32
      image_height: 24
      K: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 32.0, 0.0, 15.5, 0.0, 0.0, 11.5, 0.0, 0.0, 1.0 ]
      dist: !!opencv-matrix
         rows: 1
         cols: 5
         dt: d
         data: [ 0.0, 0.0, 0.0, 0.0, 0.0 ]
      R: !!opencv-matrix
         rows: 3
         cols: 3
         dt: d
         data: [ 0.8660254037844384, -0.5000000000000004, 0.0, -0.1581138830084191, -0.273861278752583, -0.9486832980505138, 0.4743416490252573, 0.8215838362577489, -0.31622776601683794 ]
      t: !!opencv-matrix
         rows: 3
         cols: 1
         dt: d
         data: [ -0.0, 0.4743416490252568, 3.320391543176798 ]
