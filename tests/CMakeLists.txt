# Catch2 v2 test binaries, one per source folder, mirroring the sources
# (tests/kernel/census.cpp tests kernel/census.h, and so on). Each binary
# links only what it tests; no test binary includes everything.
find_package(Catch2 2.13 REQUIRED)
include(Catch)
# Every discovered test runs with --warn NoTests: a test whose name does not
# select itself (catch_discover_tests splits names at ';') fails instead of
# passing with nothing run.

add_library(vsdm_test_main OBJECT main.cpp)
target_link_libraries(vsdm_test_main PUBLIC Catch2::Catch2)

# The exact rational oracle of the tests is GMP's mpq (gmpxx), independent of
# CGAL's filtered predicates that the kernel uses.
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)

add_executable(test_kernel
  kernel/orientation.cpp
  kernel/census.cpp
  kernel/topology.cpp
  kernel/surface_topology.cpp
  kernel/validation.cpp
  kernel/cube_mesh.cpp
  kernel/reorient.cpp
  kernel/link_kernel.cpp
  kernel/exact_lp.cpp
  kernel/kernel_polytope.cpp
  kernel/chords.cpp
)
target_link_libraries(test_kernel PRIVATE vsdm_test_main vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
catch_discover_tests(test_kernel EXTRA_ARGS --warn NoTests)

add_executable(test_io
  io/double_format.cpp
  io/text_scanner.cpp
  io/file_util.cpp
  io/medit.cpp
  io/vtk_legacy.cpp
  io/vtu_writer.cpp
  io/gmsh.cpp
  io/tetgen.cpp
  io/round_trip.cpp
  io/sha256.cpp
  io/json_writer.cpp
  # issue 5: surface formats, JSON reader
  io/surface_io.cpp
  io/json_reader.cpp
  # issue 4: label images and repairs
  io/label_image.cpp
  io/image_repair.cpp
)
target_link_libraries(test_io PRIVATE vsdm_test_main vsdm_io)
catch_discover_tests(test_io EXTRA_ARGS --warn NoTests)

# The command-line tool, run as a user runs it: exit codes, reports, errors.
add_executable(test_cli cli/commands.cpp cli/map.cpp)
target_link_libraries(test_cli PRIVATE vsdm_test_main vsdm_io ${GMPXX_LIBRARY} ${GMP_LIBRARY})
target_include_directories(test_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/kernel)
target_compile_definitions(test_cli PRIVATE VSDM_EXE="$<TARGET_FILE:vsdm>")
add_dependencies(test_cli vsdm)
catch_discover_tests(test_cli EXTRA_ARGS --warn NoTests)

# The vSDM stages.
add_executable(test_mapping
  # Correction method 1 (issue 3)
  mapping/correction.cpp
  # vSDM volume stages (issue 6)
  mapping/relaxation.cpp
  mapping/volume_distortion.cpp
  mapping/preserving_map.cpp
  mapping/inner_target.cpp
  mapping/surface_correction.cpp
  mapping/surface_distance.cpp
  mapping/map_certificate.cpp
  mapping/vsdm_pipeline.cpp
  # mSDM (issue 5)
  mapping/targets.cpp
  mapping/surface_predicates.cpp
  mapping/moving_point_grid.cpp
  mapping/msdm.cpp
  mapping/surface_certificate.cpp
)
target_link_libraries(test_mapping PRIVATE vsdm_test_main vsdm_mapping vsdm_io ${GMPXX_LIBRARY} ${GMP_LIBRARY})
target_include_directories(test_mapping PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/kernel)
catch_discover_tests(test_mapping EXTRA_ARGS --warn NoTests)

# Organ models from label images and the phantom (Mesh_3; issue 4).
add_executable(test_mesher
  mesher/image_mesher.cpp
  mesher/mesh_image_cli.cpp
)
target_link_libraries(test_mesher PRIVATE vsdm_test_main vsdm_mesher)
target_compile_definitions(test_mesher PRIVATE VSDM_EXE="$<TARGET_FILE:vsdm>")
add_dependencies(test_mesher vsdm)
catch_discover_tests(test_mesher EXTRA_ARGS --warn NoTests)
