# libFuzzer harnesses, one per attack surface: the four mesh readers (each
# with a write + read-back round trip) and a differential harness of the
# exact census against a GMP rational oracle. Built only with
# -DVSDM_BUILD_FUZZ=ON and clang (14 is what CI has).
#
# The libraries under test must carry coverage instrumentation and the
# sanitizers too, so the flags are set for the whole build on the command
# line, not here (nothing global is set in this file):
#
#   CC=clang-14 CXX=clang++-14 cmake -S . -B fuzz-build -DVSDM_BUILD_FUZZ=ON \
#     -DVSDM_BUILD_TESTS=OFF -DVSDM_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fsanitize=fuzzer-no-link -fno-sanitize-recover=undefined"
#   cmake --build fuzz-build -j1
#
# Each harness adds -fsanitize=fuzzer (libFuzzer's main) at compile and link.
# fuzz/run.sh does all of this and runs every harness on a copy of its seed
# corpus (fuzz/corpus/<harness>/).

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VSDM_BUILD_FUZZ needs clang (libFuzzer); configure with CXX=clang++-14")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "VSDM_BUILD_FUZZ without -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS: the "
                  "libraries are not instrumented, so the fuzzer is blind to their coverage "
                  "(see the command at the top of fuzz/CMakeLists.txt)")
endif()

# The census oracle is GMP's mpq, independent of CGAL's filtered predicates.
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)

# vsdm_add_fuzzer(NAME LIBS...): a harness NAME.cpp linked with LIBS.
# fuzz/run.sh runs every harness declared with a vsdm_add_fuzzer line.
function(vsdm_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# Mesh readers: parse, then write and read back bit for bit (VTU: XML by
# expat, base64, appended raw data, zlib blocks).
vsdm_add_fuzzer(fuzz_medit vsdm_io)
vsdm_add_fuzzer(fuzz_vtk_legacy vsdm_io)
vsdm_add_fuzzer(fuzz_vtu vsdm_io)
vsdm_add_fuzzer(fuzz_gmsh vsdm_io)
vsdm_add_fuzzer(fuzz_tetgen vsdm_io)
# The exact census against a GMP rational oracle.
vsdm_add_fuzzer(fuzz_census vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# Chords of internal structures and their splits, against a brute-force
# count and a GMP rational orientation of every new tet.
vsdm_add_fuzzer(fuzz_chords vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# vsdm prepare (vertex order, structure repairs, chords with the boundary)
# against its invariants in GMP rationals and validate_mesh.
vsdm_add_fuzzer(fuzz_prepare vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# Corner cuts where a structure touches the boundary at a vertex, against
# GMP rational volumes, a brute-force contact count and validate_mesh.
vsdm_add_fuzzer(fuzz_corner_cut vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# Kernel regions of link polyhedra against a rational vertex-enumeration oracle.
vsdm_add_fuzzer(fuzz_link_kernel vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
vsdm_add_fuzzer(fuzz_inr vsdm_io)
# NIfTI-1/2, Analyze 7.5 and MGH: parse, write NIfTI-2, read back bit for bit.
vsdm_add_fuzzer(fuzz_image vsdm_io)
vsdm_add_fuzzer(fuzz_surface_io vsdm_io)
vsdm_add_fuzzer(fuzz_json vsdm_io)
# The surface predicates (ray crossings, radial-bijection certificate) against GMP rationals.
vsdm_add_fuzzer(fuzz_surface_predicates vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# The inversion margin against GMP rationals (soundness, the non-positive
# case, scale invariance), and the float32 census against MPFR's rounding
# and GMP's signs (issue 13).
find_library(MPFR_LIBRARY mpfr REQUIRED)
vsdm_add_fuzzer(fuzz_inversion_margin vsdm_kernel ${GMPXX_LIBRARY} ${GMP_LIBRARY})
vsdm_add_fuzzer(fuzz_float32_census vsdm_kernel ${GMPXX_LIBRARY} ${MPFR_LIBRARY} ${GMP_LIBRARY})
# The target-volume description of vsdm map (cli/target_input.cpp).
vsdm_add_fuzzer(fuzz_target_volume vsdm_mapping vsdm_io)
target_sources(fuzz_target_volume PRIVATE ${PROJECT_SOURCE_DIR}/cli/target_input.cpp)
# The certificate of a volume map (mapping/certificate/map_certificate.h) against GMP rationals.
vsdm_add_fuzzer(fuzz_map_certificate vsdm_mapping ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# Correction methods 1 and 2 (mapping/volume/surface_correction.h) against GMP rationals.
vsdm_add_fuzzer(fuzz_surface_correction vsdm_mapping ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# The work budget of correction methods 1 and 2 on hard tangles, against GMP rationals.
vsdm_add_fuzzer(fuzz_correction_budget vsdm_mapping ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# The jam breaker (mapping/volume/jam_breaker.h) on hard tangles, free and sliding, against GMP rationals.
vsdm_add_fuzzer(fuzz_jam_breaker vsdm_mapping ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# The global untangler (untangle_free_vertices, mapping/volume/jam_breaker.h) on hard tangles, against GMP rationals.
vsdm_add_fuzzer(fuzz_untangle vsdm_mapping ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# v9's region lift (mapping/volume/region_lift.h) on crushed and tangled cubes, against GMP rationals.
vsdm_add_fuzzer(fuzz_region_lift vsdm_mapping ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# The same with the boundary of crushed balls sliding along their sphere (RegionLiftSurfaces), against GMP rationals.
vsdm_add_fuzzer(fuzz_region_lift_slides vsdm_mapping ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# v6's side check (mapping/volume/side_check.h) on star-shaped surfaces, the sides judged exactly (GMP).
vsdm_add_fuzzer(fuzz_side_check vsdm_mapping ${GMPXX_LIBRARY} ${GMP_LIBRARY})
