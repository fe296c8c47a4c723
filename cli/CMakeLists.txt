# The vsdm command-line tool: a thin layer over the libraries. The commands
# are a library, vsdm_cli, so that the Python module (python/) reports what
# the tool reports, with its messages; the tool is main.cpp over it.
add_library(vsdm_cli STATIC
  command_specs.cpp         # every command's usage and options (--help)
  options.cpp
  report.cpp
  check_command.cpp
  convert_command.cpp
  demo_command.cpp
  generate_command.cpp
  untangle_command.cpp      # issue 3
  map_surface_command.cpp   # issue 5
  map_command.cpp           # issue 6: vSDM v1-v8
  map_job.cpp               # shared with the Python module (issue 15)
  map_output.cpp
  quality_report.cpp        # issue 13: quality figures
  target_input.cpp
  mesh_image_command.cpp    # issue 4
  phantom_command.cpp       # issue 4
  split_chords_command.cpp  # outer chords (issue 6)
  prepare_command.cpp       # issue 12: meshes made elsewhere
)
target_include_directories(vsdm_cli PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(vsdm_cli PUBLIC vsdm_organ vsdm_mapping vsdm_io vsdm_kernel)

add_executable(vsdm main.cpp)
target_link_libraries(vsdm PRIVATE vsdm_cli)
