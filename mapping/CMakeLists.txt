# vsdm_mapping: mSDM and vSDM, the paper's steps m1-m4 and v1-v8, with the
# targets, the Table 1 metrics and the certificates of the maps. Uses the
# kernel (never io); CGAL only in the .cpp files marked so.
add_library(vsdm_mapping
  # target/: target surfaces (phi of Eq. 1) and the inner-target placement
  target/sphere_target.cpp
  target/ellipsoid_target.cpp
  target/mesh_target.cpp                # CGAL (AABB tree)
  target/icosphere.cpp
  target/principal_axes.cpp             # Eigen
  target/inner_target.cpp               # v5: LT pose (PCA), placement (Eigen)
  # surface/: mSDM (section 2, m1-m4): vsdm map-surface, and v1, v5
  surface/msdm.cpp
  surface/sdm_fit.cpp                   # m1
  surface/foldover_removal.cpp          # m2, Eq. (1)
  surface/convex_embedding.cpp          # m2's fallback: Tutte + stereographic (Eigen)
  surface/ffd_landmarks.cpp             # m3
  surface/angle_area_optimization.cpp   # m4, Eqs. (2)-(6)
  surface/fold_test.cpp
  surface/surface_rings.cpp
  surface/moving_point_grid.cpp
  # volume/: the vSDM volume stages (section 3)
  volume/relaxation.cpp                 # v2/v6 (Eigen)
  volume/correction.cpp                 # v3/v7: Correction method 1 (vsdm untangle)
  volume/surface_correction.cpp         # v3/v7: Correction method 2
  volume/jam_breaker.cpp                # v3/v7: regions untangled together when methods 1 and 2 jam
  volume/preserving_map.cpp             # v4/v8, Eqs. (7)-(10)
  volume/quality_optimization.cpp       # v9: max-min quality (issue 13)
  volume/ball_distortion.cpp            # v9: Table 1's smooth count over a ball
  volume/region_lift.cpp                # v9: free vertices around a stalled tet raised together
  volume/side_check.cpp                 # v6: free vertices put back on their side of each IMS and the OMS
  # metrics/: Table 1 and the mSDM figures
  metrics/volume_distortion.cpp         # r_angle, r_vol
  metrics/surface_distance.cpp          # e_d, Eq. (11)
  metrics/surface_distortion.cpp        # mSDM r_angle, r_area, E_s
  metrics/distribution.cpp              # issue 13: summaries of per-element figures
  metrics/tet_quality.cpp               # issue 13: mean ratio, volume and area shares
  metrics/map_quality.cpp               # issue 13: quality of a mesh and of a map
  # certificate/: what "certified" means for a surface map and a volume map
  certificate/surface_certificate.cpp
  certificate/map_certificate.cpp
  # pipeline/: v1-v8 end to end (vsdm map)
  pipeline/surface_constraints.cpp
  pipeline/vsdm_pipeline.cpp
)
target_include_directories(vsdm_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsdm_mapping PUBLIC vsdm_kernel PRIVATE CGAL::CGAL Eigen3::Eigen Threads::Threads)
