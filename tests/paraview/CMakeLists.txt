# ParaView opens what mlsls writes: a 2-rank run of the single vortex, read back with
# pvpython (offscreen). Skipped (exit 77) where Debian's paraview is not installed.
find_program(MLSLS_PVPYTHON pvpython)
add_test(NAME paraview.opens_fields
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_paraview_check.sh "${MLSLS_PVPYTHON}"
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_fields.py ${CMAKE_CURRENT_BINARY_DIR}/run
                 ${MLSLS_MPIEXEC} ${MLSLS_MPIEXEC_FLAGS} -n 2 $<TARGET_FILE:mlsls>)
set_tests_properties(paraview.opens_fields PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME paraview.opens_particles_and_surfaces
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_paraview_check.sh "${MLSLS_PVPYTHON}"
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_tracking.py ${CMAKE_CURRENT_BINARY_DIR}/run_tracking
                 ${MLSLS_MPIEXEC} ${MLSLS_MPIEXEC_FLAGS} -n 2 $<TARGET_FILE:mlsls>)
set_tests_properties(paraview.opens_particles_and_surfaces PROPERTIES SKIP_RETURN_CODE 77
                     TIMEOUT 300)
