%YAML:1.0
---
image_width: 1024
image_height: 768
camera_count: 2
camera_0_K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.7265083956791764e+03, 0., 5.1913083595223327e+02, 0.,
       1.7226521826035714e+03, 3.7761858719935265e+02, 0., 0., 1. ]
camera_0_dist: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -1.5527019354946134e-01, 8.5882849744571210e-01,
       4.8275227894185754e-04, -5.9130249378873097e-04,
       -6.5324941413350111e+00 ]
camera_0_R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ -9.9417818213661868e-01, -1.0761637629148241e-01,
       5.3345775294989101e-03, -3.9693893919176999e-02,
       3.1977250905177601e-01, -9.4666252552864105e-01,
       1.0017053932699620e-01, -9.4136297888148424e-01,
       -3.2218256477084051e-01 ]
camera_0_t: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 1.1799477658119488e+03, 2.4054603953643948e+02,
       3.0892624951945027e+03 ]
camera_1_K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.7135187907032928e+03, 0., 5.0042174658278873e+02, 0.,
       1.7166883636384564e+03, 3.9177708390094455e+02, 0., 0., 1. ]
camera_1_dist: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -1.2102229067464156e-01, 1.2860768236280237e-01,
       -7.6820912509886795e-04, 5.3653321338653019e-04,
       1.5932745545605667e+00 ]
camera_1_R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ -9.9520971946073156e-01, 9.7628924080373145e-02,
       -5.1193235686642080e-03, 3.5312469738698157e-02,
       3.1015190948179860e-01, -9.5003095871963450e-01,
       -9.1162732362766910e-02, -9.4566081986497830e-01,
       -3.1211371325280080e-01 ]
camera_1_t: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 1.2222012527181969e+03, 1.3587220760709215e+02,
       3.3725860968390361e+03 ]
...
---
calibration_model: bundle
camera_0_nodes_used: 484
camera_0_nodes_skipped: 0
camera_0_nodes_rejected: 0
camera_0_nodes_held_out: 121
camera_0_rms_px: 8.8257680312212664e-02
camera_0_max_px: 2.3042498213165122e-01
camera_1_nodes_used: 484
camera_1_nodes_skipped: 0
camera_1_nodes_rejected: 0
camera_1_nodes_held_out: 121
camera_1_rms_px: 9.4528800312879011e-02
camera_1_max_px: 2.1649287882496646e-01
