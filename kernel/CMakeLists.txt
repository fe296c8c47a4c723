# vsdm_kernel: the mesh model, the exact layer, link geometry and the
# connectivity repairs. It uses nothing else of vsdm (io and mapping use it).
# CGAL, GMP and MPFR are private: public headers are CGAL-free. CGAL lives
# only in the .cpp files marked below, to keep builds lean.
add_library(vsdm_kernel
  # mesh/: the mesh model, topology, validation (docs/architecture.md)
  mesh/topology.cpp
  mesh/surface_topology.cpp
  mesh/validation.cpp
  mesh/vertex_colouring.cpp
  # exact/: exact predicates and the census
  exact/orientation.cpp         # CGAL
  exact/census.cpp              # CGAL
  exact/surface_predicates.cpp  # CGAL
  # link/: star-shapedness and kernel regions (steps v3/v7)
  link/link_kernel.cpp
  link/exact_lp.cpp             # CGAL (QP solver, exact)
  link/kernel_polytope.cpp
  # parallel/: the thread pool of the loops that are embarrassingly parallel
  parallel/thread_pool.cpp
  # generate/: Kuhn cube meshes (vsdm generate, tests, benchmarks)
  generate/cube_mesh.cpp
  # repair/: vertex order, chords (connectivity vSDM needs)
  repair/reorient.cpp
  repair/chords.cpp
)
target_include_directories(vsdm_kernel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsdm_kernel PUBLIC Threads::Threads PRIVATE CGAL::CGAL)
