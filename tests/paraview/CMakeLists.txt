# ParaView reads what densa writes and examples/paraview_state.py works (docs/paraview.md), under
# Debian 12's ParaView 5.11: .ci/install-paraview.sh (run by .ci/install-deps.sh) unpacks it into
# DENSA_PARAVIEW_PREFIX beside the system VTK. Without pvpython or Xvfb the two tests are still
# registered, and fail saying what is missing.
set(DENSA_PARAVIEW_PREFIX "${PROJECT_SOURCE_DIR}/build/paraview"
    CACHE PATH "where .ci/install-paraview.sh unpacked ParaView (PREFIX/usr/bin/pvpython)")
find_program(DENSA_PVPYTHON pvpython HINTS "${DENSA_PARAVIEW_PREFIX}/usr/bin")
find_program(DENSA_XVFB Xvfb)

set(run_dir "${CMAKE_CURRENT_BINARY_DIR}/small_run")
set(tests ParaView.ReadsTheThreeSeriesWithEveryNamedArray
          ParaView.StateScriptWritesAStateAndAScreenshotWithDensaRendersColours)

if(NOT DENSA_PVPYTHON OR NOT DENSA_XVFB)
  set(missing "")
  if(NOT DENSA_PVPYTHON)
    string(APPEND missing " pvpython (looked in ${DENSA_PARAVIEW_PREFIX}/usr/bin and on PATH)")
  endif()
  if(NOT DENSA_XVFB)
    string(APPEND missing " Xvfb")
  endif()
  foreach(name IN LISTS tests)
    add_test(NAME ${name}
             COMMAND sh -c "echo 'not found:${missing}; run bash .ci/install-paraview.sh (as root), then cmake again' >&2; exit 1")
  endforeach()
  return()
endif()

# pvpython's prefix: PREFIX/usr/bin/pvpython.
get_filename_component(pv_root "${DENSA_PVPYTHON}/../../.." ABSOLUTE)
set(pv_environment
    "LD_LIBRARY_PATH=${pv_root}/usr/lib/x86_64-linux-gnu:${pv_root}/usr/lib/x86_64-linux-gnu/paraview-5.11"
    "PYTHONPATH=${pv_root}/usr/lib/python3/dist-packages")

add_test(NAME ParaView.SmallRun
         COMMAND sh -c "rm -rf \"$1\" && exec \"$2\" run \"$3\" --out \"$1\"" sh ${run_dir}
                 $<TARGET_FILE:densa> ${CMAKE_CURRENT_SOURCE_DIR}/small_run.toml)
set_tests_properties(ParaView.SmallRun PROPERTIES FIXTURES_SETUP paraview_run TIMEOUT 300)

add_test(NAME ParaView.ReadsTheThreeSeriesWithEveryNamedArray
         COMMAND ${DENSA_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/read_series_test.py ${run_dir}
                 ${PROJECT_SOURCE_DIR}/docs/paraview.md)
add_test(NAME ParaView.StateScriptWritesAStateAndAScreenshotWithDensaRendersColours
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/with_xvfb.sh ${DENSA_XVFB} ${DENSA_PVPYTHON}
                 ${CMAKE_CURRENT_SOURCE_DIR}/state_script_test.py ${DENSA_PVPYTHON} ${run_dir}
                 ${PROJECT_SOURCE_DIR}/examples/paraview_state.py
                 ${PROJECT_SOURCE_DIR}/render/colormap.cpp ${CMAKE_CURRENT_BINARY_DIR}/state)
set_tests_properties(${tests} PROPERTIES FIXTURES_REQUIRED paraview_run TIMEOUT 300
                                         ENVIRONMENT "${pv_environment}")
