# vsdm_kernel: the mesh model, the exact layer, link geometry and the
# connectivity repairs. It uses nothing else of vsdm (io and mapping use it).
# CGAL, GMP and MPFR are private: public headers are CGAL-free. CGAL lives
# only in the .cpp files marked below, to keep builds lean.
add_library(vsdm_kernel
  # mesh/: the mesh model, topology, validation (docs/architecture.md)
  mesh/topology.cpp
  mesh/surface_topology.cpp
  mesh/validation.cpp
  mesh/solid_angle.cpp
  mesh/vertex_colouring.cpp
  # exact/: exact predicates and the census
  exact/orientation.cpp         # CGAL
  exact/census.cpp              # CGAL
  exact/surface_predicates.cpp  # CGAL
  exact/inversion_margin.cpp    # GMP (rational fallback)
  exact/float32_census.cpp
  # link/: star-shapedness and kernel regions (steps v3/v7)
  link/link_kernel.cpp
  link/exact_lp.cpp             # CGAL (QP solver, exact)
  link/kernel_polytope.cpp
  # parallel/: the thread pool of the loops that are embarrassingly parallel
  parallel/thread_pool.cpp
  # generate/: Kuhn cube meshes (vsdm generate, tests, benchmarks)
  generate/cube_mesh.cpp
  # repair/: vertex order, chords, structure surfaces (vsdm prepare)
  repair/reorient.cpp
  repair/chords.cpp
  repair/ball_growth.cpp
  repair/vertex_cover.cpp
  repair/structure_facts.cpp
  repair/stubs.cpp
  repair/structure_repair.cpp
  repair/corner_cut.cpp
  repair/prepare.cpp
)
target_include_directories(vsdm_kernel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsdm_kernel PUBLIC Threads::Threads PRIVATE CGAL::CGAL)
# The inversion margin's rational fallback uses GMP's C++ interface.
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
target_link_libraries(vsdm_kernel PRIVATE ${GMPXX_LIBRARY} ${GMP_LIBRARY})
