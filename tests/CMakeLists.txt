# Every *_test.cpp under tests/ (whose folders mirror the sources': engine/state/, io/, app/ ...;
# cli/ runs the densa binary; support/ holds the shared helpers) goes into one GoogleTest binary;
# each TEST is its own ctest entry.
include(GoogleTest)
file(GLOB_RECURSE DENSA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(densa_tests ${DENSA_TEST_SOURCES})
target_link_libraries(densa_tests PRIVATE densa_app GTest::gtest GTest::gtest_main densa_warnings)
target_compile_definitions(densa_tests PRIVATE DENSA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DENSA_BINARY="$<TARGET_FILE:densa>")
add_dependencies(densa_tests densa)
gtest_discover_tests(densa_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The force pass's software prefetches are in the object code (engine/parallel/prefetch.hpp).
find_program(DENSA_OBJDUMP objdump)
if(DENSA_OBJDUMP AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME PrefetchEmitted.PairLoopsParticlePassAndDrift
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/engine/parallel/prefetch_emitted_test.sh
                   ${DENSA_OBJDUMP} $<TARGET_FILE:densa_engine>)
endif()

# bench/compare_builds.sh, the paired A/B comparison of two builds (docs/performance.md).
find_program(DENSA_TASKSET taskset)
if(DENSA_TASKSET)
  add_test(NAME CompareBuilds.SameBuildGivesARatioAndBadArgumentsExitWith2
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bench/compare_builds_test.sh
                   ${PROJECT_SOURCE_DIR}/bench/compare_builds.sh $<TARGET_FILE:densa>)
endif()

# examples/paper's Python (docs/paper.md): its pytest suite and its lint (flake8), with a
# python3 that has numpy, scipy, pandas, matplotlib and pytest (Debian's packages, from
# .ci/install-deps.sh). When another python3 comes first on PATH (pyenv, a venv) without them,
# the system's /usr/bin/python3 is taken.
find_package(Python3 COMPONENTS Interpreter)
set(DENSA_PYTHON "")
foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
  if(NOT DENSA_PYTHON AND EXISTS "${candidate}")
    execute_process(COMMAND "${candidate}" -c "import numpy, scipy, pandas, matplotlib, pytest"
                    RESULT_VARIABLE densa_python_rc OUTPUT_QUIET ERROR_QUIET)
    if(densa_python_rc EQUAL 0)
      set(DENSA_PYTHON "${candidate}")
    endif()
  endif()
endforeach()
set(DENSA_PAPER_DIR ${PROJECT_SOURCE_DIR}/examples/paper)
if(DENSA_PYTHON)
  add_test(NAME PaperPython.Pytest
           COMMAND ${DENSA_PYTHON} -m pytest -q -p no:cacheprovider tests
           WORKING_DIRECTORY ${DENSA_PAPER_DIR})
  set_tests_properties(PaperPython.Pytest PROPERTIES TIMEOUT 900
                       ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  # The README's measured table is what examples/readme/readme_table.py makes of the committed
  # collected table.
  set(DENSA_README_DIR ${PROJECT_SOURCE_DIR}/examples/readme)
  add_test(NAME ReadmeTable.Pytest
           COMMAND ${DENSA_PYTHON} -m pytest -q -p no:cacheprovider test_readme_table.py
           WORKING_DIRECTORY ${DENSA_README_DIR})
  set_tests_properties(ReadmeTable.Pytest PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  add_test(NAME ReadmeTable.MatchesCommittedTable
           COMMAND ${DENSA_PYTHON} readme_table.py readme_table.csv --check ${PROJECT_SOURCE_DIR}/README.md
           WORKING_DIRECTORY ${DENSA_README_DIR})
  # The flow curves of docs/thickening.md.
  set(DENSA_THICKENING_DIR ${PROJECT_SOURCE_DIR}/examples/thickening)
  add_test(NAME Thickening.Pytest
           COMMAND ${DENSA_PYTHON} -m pytest -q -p no:cacheprovider test_flow_curve.py
           WORKING_DIRECTORY ${DENSA_THICKENING_DIR})
  set_tests_properties(Thickening.Pytest PROPERTIES
                       ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  execute_process(COMMAND ${DENSA_PYTHON} -m flake8 --version RESULT_VARIABLE densa_flake8_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(densa_flake8_rc EQUAL 0)
    add_test(NAME PaperPython.Flake8 COMMAND ${DENSA_PYTHON} -m flake8
             WORKING_DIRECTORY ${DENSA_PAPER_DIR})
    add_test(NAME ReadmeTable.Flake8 COMMAND ${DENSA_PYTHON} -m flake8
             WORKING_DIRECTORY ${DENSA_README_DIR})
    add_test(NAME Thickening.Flake8 COMMAND ${DENSA_PYTHON} -m flake8
             WORKING_DIRECTORY ${DENSA_THICKENING_DIR})
  else()
    message(WARNING "flake8 is not installed: examples/paper is not linted "
                    "(bash .ci/install-deps.sh installs it)")
  endif()
else()
  message(WARNING "no python3 with numpy, scipy, pandas, matplotlib and pytest: the tests of "
                  "examples/paper are not registered (bash .ci/install-deps.sh installs them)")
endif()

# ParaView reads the run's .pvd series; examples/paraview_state.py works (tests/paraview/).
add_subdirectory(paraview)

# A sweep through a real one-node SLURM (tests/slurm/, docs/sweeps.md): ctest starts munge,
# slurmctld and slurmd before the test and stops them after it (fixtures); without the SLURM
# packages or root the test is skipped.
set(DENSA_SLURM_STATE ${CMAKE_CURRENT_BINARY_DIR}/slurm-state)
add_test(NAME SlurmCluster.Start
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/start_cluster.sh ${DENSA_SLURM_STATE})
add_test(NAME SlurmCluster.Stop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/stop_cluster.sh ${DENSA_SLURM_STATE})
add_test(NAME SlurmSweep.StoppedTaskIsRequeuedAndTheTableEqualsTheLocalSweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/sweep_on_slurm_test.sh $<TARGET_FILE:densa>
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm-sweep)
set_tests_properties(SlurmCluster.Start PROPERTIES FIXTURES_SETUP slurm_cluster)
set_tests_properties(SlurmCluster.Stop PROPERTIES FIXTURES_CLEANUP slurm_cluster)
set_tests_properties(SlurmSweep.StoppedTaskIsRequeuedAndTheTableEqualsTheLocalSweep PROPERTIES
                     FIXTURES_REQUIRED slurm_cluster SKIP_RETURN_CODE 77 TIMEOUT 600)
