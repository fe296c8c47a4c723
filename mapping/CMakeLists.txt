# vsdm_mapping: the vSDM stages of the paper. Uses the kernel; CGAL only in
# the .cpp files marked so.
add_library(vsdm_mapping
  # Correction method 1 (section 3.1, steps v3/v7): vsdm untangle
  correction.cpp
  # vSDM volume stages (section 3, issue 6)
  relaxation.cpp                # v2/v6 (Eigen)
  volume_distortion.cpp         # Table 1: r_angle, r_vol
  preserving_map.cpp            # v4/v8, Eqs. (7)-(10)
  inner_target.cpp              # v5: LT pose (PCA), placement (Eigen)
  surface_correction.cpp        # v3/v7: Correction method 2 (constrained vertices along their target)
  surface_distance.cpp          # Table 1: e_d, Eq. (11)
  map_certificate.cpp           # the certificate of a volume map
  vsdm_pipeline.cpp             # v1-v8
  # mSDM surface mapping (section 2, steps m1-m4): vsdm map-surface
  sphere_target.cpp
  ellipsoid_target.cpp
  mesh_target.cpp               # CGAL (AABB tree)
  surface_rings.cpp
  moving_point_grid.cpp
  surface_distortion.cpp
  fold_test.cpp
  sdm_fit.cpp                   # m1
  foldover_removal.cpp          # m2
  ffd_landmarks.cpp             # m3
  angle_area_optimization.cpp   # m4
  msdm.cpp
  surface_certificate.cpp
  icosphere.cpp
  principal_axes.cpp            # Eigen
)
target_include_directories(vsdm_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsdm_mapping PUBLIC vsdm_kernel PRIVATE CGAL::CGAL Eigen3::Eigen Threads::Threads)
