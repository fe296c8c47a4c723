# vsdm_kernel: the mesh model, topology, validation and the exact layer.
# CGAL, GMP and MPFR are private: public headers are CGAL-free. CGAL lives
# only in the .cpp files marked below, to keep builds lean.
add_library(vsdm_kernel
  census.cpp            # CGAL
  orientation.cpp       # CGAL
  topology.cpp
  surface_topology.cpp
  validation.cpp
  reorient.cpp
  # Link geometry (issue 3): star-shapedness and kernel regions
  link_kernel.cpp
  exact_lp.cpp          # CGAL (QP solver, exact)
  kernel_polytope.cpp
  # Surface predicates (issue 5)
  surface_predicates.cpp  # CGAL
  cube_mesh.cpp
  chords.cpp
)
target_include_directories(vsdm_kernel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsdm_kernel PRIVATE CGAL::CGAL)
