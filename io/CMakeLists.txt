# vsdm_io: file formats. Depends on the kernel's mesh model only; no CGAL.
add_library(vsdm_io
  # common/: text scanning, round-trip doubles, atomic files, digests
  common/double_format.cpp
  common/text_scanner.cpp
  common/file_util.cpp
  common/base64.cpp
  common/sha256.cpp
  common/zlib_stream.cpp
  common/xml_tree.cpp
  # mesh/: labelled tet meshes
  mesh/mesh_io.cpp
  mesh/medit_reader.cpp
  mesh/medit_writer.cpp
  mesh/vtk_cell_types.cpp
  mesh/label_arrays.cpp
  mesh/vtk_legacy_reader.cpp
  mesh/vtk_legacy_writer.cpp
  mesh/vtu_data_array.cpp
  mesh/vtu_reader.cpp
  mesh/vtu_writer.cpp
  mesh/gmsh_mesh.cpp
  mesh/gmsh_reader.cpp
  mesh/gmsh_binary_reader.cpp
  mesh/gmsh_writer.cpp
  mesh/tetgen_reader.cpp
  mesh/tetgen_writer.cpp
  # surface/: triangle surfaces (OFF, OBJ, STL)
  surface/surface_io.cpp
  # json/: reports and target descriptions
  json/json_writer.cpp
  json/json_reader.cpp
  # image/: label images (INR, NIfTI-1/2, Analyze 7.5, MGH; gzip)
  image/label_image.cpp
  image/voxel_data.cpp
  image/nifti_image.cpp
  image/mgh_image.cpp
  image/image_io.cpp
  # organ/, the part without CGAL: segmentation repairs (vsdm_organ has the rest)
  organ/voxel_repair.cpp     # digital topology and the mask repairs
  organ/organ_image.cpp      # the organ and structures: labels, repairs, crop
)
target_include_directories(vsdm_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsdm_io PUBLIC vsdm_kernel)
find_package(ZLIB REQUIRED)
find_package(EXPAT REQUIRED)  # Debian libexpat1-dev: the XML of .vtu files
target_link_libraries(vsdm_io PRIVATE ZLIB::ZLIB EXPAT::EXPAT)

# vsdm_organ (io/organ/): organ models from segmentation images and the
# built-in phantom: CGAL Mesh_3 and the model assembly (the repairs, which
# need no CGAL, are in vsdm_io so that a reader's fuzz build never compiles
# Mesh_3). Mesh_3 translation units are heavy (about 50 s and 3 GB each):
# image_mesher.cpp is the only one.
add_library(vsdm_organ
  organ/image_mesher.cpp     # CGAL Mesh_3: the only translation unit that instantiates it
  organ/phantom.cpp
  organ/organ_model.cpp
)
target_include_directories(vsdm_organ PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsdm_organ PUBLIC vsdm_io PRIVATE CGAL::CGAL)
