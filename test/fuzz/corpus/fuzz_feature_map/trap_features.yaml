# tag_amcl feature map (docs/features.md): walls as oriented lines
# x cos(alpha) + y sin(alpha) = c (normal from the free side into the wall)
# and landmark points, in the map frame.
format: tag_amcl_feature_map
version: 1
grid: {origin: [-5.5, -4.5, 0], cell_size: 0.5, width: 22, height: 18, neighbourhood: 1}
lines:
  - {alpha: 1.5707963267949, c: 2, start: [3, 2], end: [-3, 2], inliers: 120, var_alpha: 5.78743894251916e-07, var_c: 1.73611111111111e-06, cov_alpha_c: -4.71192184290449e-23}
  - {alpha: -1.5707963267949, c: 2, start: [-3, -2], end: [3, -2], inliers: 120, var_alpha: 5.78743894251916e-07, var_c: 1.73611111111111e-06, cov_alpha_c: 8.56713062346271e-23}
  - {alpha: -6.12323399573677e-17, c: 3, start: [3, -2], end: [3, -0.8], inliers: 24, var_alpha: 7.2463768115942e-05, var_c: 0.000150709541062802, cov_alpha_c: -0.000101449275362319}
  - {alpha: -6.12323399573677e-17, c: 3, start: [3, 0.8], end: [3, 2], inliers: 24, var_alpha: 7.2463768115942e-05, var_c: 0.000150709541062802, cov_alpha_c: 0.000101449275362319}
  - {alpha: -3.14159265358979, c: 3, start: [-3, 2], end: [-3, 0.8], inliers: 24, var_alpha: 7.2463768115942e-05, var_c: 0.000150709541062802, cov_alpha_c: -0.000101449275362319}
  - {alpha: -3.14159265358979, c: 3, start: [-3, -0.8], end: [-3, -2], inliers: 24, var_alpha: 7.2463768115942e-05, var_c: 0.000150709541062802, cov_alpha_c: 0.000101449275362319}
  - {alpha: 6.12323399573677e-17, c: 2.2, start: [2.2, -0.8], end: [2.2, 0.8], inliers: 32, var_alpha: 3.05474095796676e-05, var_c: 6.51041666666667e-06, cov_alpha_c: 3.51567181801232e-21}
  - {alpha: 1.5707963267949, c: -0.8, start: [3, -0.8], end: [2.2, -0.8], inliers: 16, var_alpha: 0.000245098039215686, var_c: 0.00166988357843137, cov_alpha_c: -0.000637254901960785}
  - {alpha: 1.5707963267949, c: -0.8, start: [-2.2, -0.8], end: [-3, -0.8], inliers: 16, var_alpha: 0.000245098039215686, var_c: 0.00166988357843137, cov_alpha_c: 0.000637254901960784}
  - {alpha: -3.14159265358979, c: 2.2, start: [-2.2, 0.8], end: [-2.2, -0.8], inliers: 32, var_alpha: 3.05474095796676e-05, var_c: 6.51041666666667e-06, cov_alpha_c: -3.09174134978729e-21}
  - {alpha: -1.5707963267949, c: -0.800000000000001, start: [-3, 0.800000000000001], end: [-2.2, 0.800000000000001], inliers: 16, var_alpha: 0.000245098039215686, var_c: 0.00166988357843137, cov_alpha_c: -0.000637254901960784}
  - {alpha: -1.5707963267949, c: -0.800000000000001, start: [2.2, 0.800000000000001], end: [3, 0.800000000000001], inliers: 16, var_alpha: 0.000245098039215686, var_c: 0.00166988357843137, cov_alpha_c: 0.000637254901960785}
  - {alpha: 6.12323399573677e-17, c: -1.5, start: [-1.5, 0.8], end: [-1.5, 1.3], inliers: 10, var_alpha: 0.00101010101010101, var_c: 0.0011344696969697, cov_alpha_c: 0.00106060606060606}
  - {alpha: 6.12323399573677e-17, c: 1, start: [1, -1.3], end: [1, -0.8], inliers: 10, var_alpha: 0.00101010101010101, var_c: 0.0011344696969697, cov_alpha_c: -0.00106060606060606}
  - {alpha: 1.5707963267949, c: 0.8, start: [-0.999999999999999, 0.8], end: [-1.5, 0.8], inliers: 10, var_alpha: 0.00101010101010101, var_c: 0.00159911616161616, cov_alpha_c: 0.00126262626262626}
  - {alpha: 1.5707963267949, c: -1.3, start: [1.5, -1.3], end: [1, -1.3], inliers: 10, var_alpha: 0.00101010101010101, var_c: 0.00159911616161616, cov_alpha_c: -0.00126262626262626}
  - {alpha: -3.14159265358979, c: -1.5, start: [1.5, -0.8], end: [1.5, -1.3], inliers: 10, var_alpha: 0.00101010101010101, var_c: 0.0011344696969697, cov_alpha_c: 0.00106060606060606}
  - {alpha: -3.14159265358979, c: 1, start: [-0.999999999999999, 1.3], end: [-1, 0.8], inliers: 10, var_alpha: 0.00101010101010101, var_c: 0.0011344696969697, cov_alpha_c: -0.00106060606060606}
  - {alpha: -1.5707963267949, c: 0.8, start: [1, -0.8], end: [1.5, -0.8], inliers: 10, var_alpha: 0.00101010101010101, var_c: 0.00159911616161616, cov_alpha_c: 0.00126262626262626}
  - {alpha: -1.5707963267949, c: -1.3, start: [-1.5, 1.3], end: [-0.999999999999999, 1.3], inliers: 10, var_alpha: 0.00101010101010101, var_c: 0.00159911616161616, cov_alpha_c: -0.00126262626262626}
points:
  - {x: 3, y: 2, kind: corner}
  - {x: -3, y: 2, kind: corner}
  - {x: -3, y: -2, kind: corner}
  - {x: 3, y: -2, kind: corner}
  - {x: 3, y: -0.8, kind: corner}
  - {x: 3, y: 0.800000000000001, kind: corner}
  - {x: -3, y: 0.8, kind: corner}
  - {x: -3, y: -0.8, kind: corner}
  - {x: 2.2, y: -0.8, kind: corner}
  - {x: 2.2, y: 0.800000000000001, kind: corner}
  - {x: -2.2, y: -0.8, kind: corner}
  - {x: -2.2, y: 0.8, kind: corner}
  - {x: -1.5, y: 0.8, kind: corner}
  - {x: -1.5, y: 1.3, kind: corner}
  - {x: 1, y: -1.3, kind: corner}
  - {x: 1, y: -0.8, kind: corner}
  - {x: -1, y: 0.8, kind: corner}
  - {x: 1.5, y: -1.3, kind: corner}
  - {x: 1.5, y: -0.8, kind: corner}
  - {x: -1, y: 1.3, kind: corner}
  - {x: 1, y: 1, kind: vertical_edge}
  - {x: 2, y: -1, kind: vertical_edge}
