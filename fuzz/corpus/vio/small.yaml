estimator:
  max_cnt: 120
  min_dist: 8
  flow_back: false
  body_T_cam: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]
  td: 0.001
