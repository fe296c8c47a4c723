# The cohort workflow's test (docs/cohorts.md): its worked example as it is
# written, and the Slurm profile with stand-ins for sbatch and sacct. Debian's
# /usr/bin/python3 runs it (it sees python3-pytest); snakemake must be on PATH.
if(EXISTS /usr/bin/python3)
  set(VSDM_WORKFLOW_PYTHON /usr/bin/python3)
else()
  find_program(VSDM_WORKFLOW_PYTHON python3 REQUIRED)
endif()
add_test(NAME workflow
         COMMAND ${VSDM_WORKFLOW_PYTHON} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_BINARY_DIR}/pytest-workflow
                 ${CMAKE_CURRENT_SOURCE_DIR}/tests
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(workflow PROPERTIES
  ENVIRONMENT "VSDM_BINARY=$<TARGET_FILE:vsdm>;VSDM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  TIMEOUT 1200)
