# Catch2 v2 test binaries, one per room of the sources, mirroring them
# (tests/kernel/exact/census.cpp tests kernel/exact/census.h, and so on).
# Each binary links only what it tests; no test binary includes everything.
# Shared helpers and the independent oracles are in tests/support/.
find_package(Catch2 2.13 REQUIRED)
include(Catch)
# Every discovered test runs with --warn NoTests: a test whose name does not
# select itself (catch_discover_tests splits names at ';') fails instead of
# passing with nothing run.

# The repository root, for tests/support/shared_data.h.
add_compile_definitions(VSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_library(vsdm_test_main OBJECT main.cpp)
target_link_libraries(vsdm_test_main PUBLIC Catch2::Catch2)

# The exact rational oracle of the tests is GMP's mpq (gmpxx), independent of
# CGAL's filtered predicates that the kernel uses.
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)

# kernel/: the mesh model, the exact layer, link geometry, repairs.
add_executable(test_kernel
  kernel/mesh/topology.cpp
  kernel/mesh/surface_topology.cpp
  kernel/mesh/validation.cpp
  kernel/mesh/solid_angle.cpp
  kernel/mesh/vertex_colouring.cpp
  kernel/parallel/thread_pool.cpp
  kernel/generate/cube_mesh.cpp
  kernel/exact/orientation.cpp
  kernel/exact/census.cpp
  kernel/exact/inversion_margin.cpp
  kernel/exact/float32_census.cpp
  kernel/exact/orientation_filter.cpp
  kernel/link/link_kernel.cpp
  kernel/link/exact_lp.cpp
  kernel/link/kernel_polytope.cpp
  kernel/repair/reorient.cpp
  kernel/repair/chords.cpp
  kernel/repair/ball_growth.cpp
  kernel/repair/vertex_cover.cpp
  kernel/repair/structure_facts.cpp
  kernel/repair/stubs.cpp
  kernel/repair/structure_repair.cpp
  kernel/repair/corner_cut.cpp
  kernel/repair/prepare.cpp
)
target_link_libraries(test_kernel PRIVATE vsdm_test_main vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
catch_discover_tests(test_kernel EXTRA_ARGS --warn NoTests)

# io/: the file formats.
add_executable(test_io
  io/common/double_format.cpp
  io/common/text_scanner.cpp
  io/common/file_util.cpp
  io/common/sha256.cpp
  io/common/zlib_stream.cpp
  io/mesh/medit.cpp
  io/mesh/vtk_legacy.cpp
  io/mesh/vtu_writer.cpp
  io/mesh/vtu_reader.cpp
  io/mesh/gmsh.cpp
  io/mesh/gmsh_binary.cpp
  io/mesh/tetgen.cpp
  io/mesh/round_trip.cpp
  io/surface/surface_io.cpp
  io/json/json_writer.cpp
  io/json/json_reader.cpp
  io/image/label_image.cpp
  io/image/nifti_image.cpp
  io/image/mgh_image.cpp
  io/image/image_io.cpp
)
target_link_libraries(test_io PRIVATE vsdm_test_main vsdm_io)
catch_discover_tests(test_io EXTRA_ARGS --warn NoTests)

# io/organ/: segmentation repairs, Mesh_3 models and the phantom.
add_executable(test_organ
  io/organ/voxel_repair.cpp
  io/organ/organ_image.cpp
  io/organ/image_mesher.cpp
)
target_link_libraries(test_organ PRIVATE vsdm_test_main vsdm_organ)
catch_discover_tests(test_organ EXTRA_ARGS --warn NoTests)

# mapping/: mSDM, the vSDM stages, targets, metrics, certificates, pipeline.
add_executable(test_mapping
  mapping/target/targets.cpp
  mapping/target/inner_target.cpp
  mapping/surface/fold_test.cpp
  mapping/surface/moving_point_grid.cpp
  mapping/surface/msdm.cpp
  mapping/surface/convex_embedding.cpp
  mapping/volume/relaxation.cpp
  mapping/volume/correction.cpp
  mapping/volume/surface_correction.cpp
  mapping/volume/jam_breaker.cpp
  mapping/volume/preserving_map.cpp
  mapping/volume/quality_optimization.cpp
  mapping/volume/region_lift.cpp
  mapping/volume/side_check.cpp
  mapping/volume/ball_distortion.cpp
  mapping/metrics/volume_distortion.cpp
  mapping/metrics/face_angles.cpp
  mapping/metrics/surface_distance.cpp
  mapping/metrics/distribution.cpp
  mapping/metrics/tet_quality.cpp
  mapping/metrics/map_quality.cpp
  mapping/certificate/surface_certificate.cpp
  mapping/certificate/map_certificate.cpp
  mapping/pipeline/surface_constraints.cpp
  mapping/pipeline/vsdm_pipeline.cpp
)
target_link_libraries(test_mapping PRIVATE vsdm_test_main vsdm_mapping vsdm_io ${GMPXX_LIBRARY} ${GMP_LIBRARY})
catch_discover_tests(test_mapping EXTRA_ARGS --warn NoTests)

# cli/: the vsdm executable, run as a user runs it: exit codes, reports,
# messages, determinism across processes, the bad-input catalogue.
add_executable(test_cli
  cli/commands.cpp
  cli/command_specs.cpp
  cli/map.cpp
  cli/mesh_image.cpp
  cli/quality.cpp
  cli/prepare.cpp
)
target_link_libraries(test_cli PRIVATE vsdm_test_main vsdm_io ${GMPXX_LIBRARY} ${GMP_LIBRARY})
target_compile_definitions(test_cli PRIVATE VSDM_EXE="$<TARGET_FILE:vsdm>")
# The table the parser and --help read, compiled into the test as it is into vsdm.
target_sources(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/cli/command_specs.cpp)
add_dependencies(test_cli vsdm)
catch_discover_tests(test_cli EXTRA_ARGS --warn NoTests)

# The layers and rooms (docs/architecture.md): no dependency against the
# layers, no cycle between rooms, and docs/architecture.svg up to date.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/architecture.py --check)
