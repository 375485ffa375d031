include(GoogleTest)
# One test program per layer; each backend test body runs for every backend present. A program
# marked THREADS runs threads of its own (LiveRun's worker beside the viewer): its tests carry
# the label `threads`, and ./tsg test builds them (target tsg_threaded_tests) and runs them under
# ThreadSanitizer too. A program marked OPENGL loads Mesa's OpenGL driver, which leaks 112 bytes
# when it is unloaded at exit; LeakSanitizer cannot name the unloaded library to ignore only
# that, so its tests run without the leak check (AddressSanitizer's other checks stay).
add_custom_target(tsg_threaded_tests)
function(tsg_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "THREADS;OPENGL" "" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE tsg_backends tsg_model tsg_session tsg_scene tsg_measure tsg_molecule
                        tsg_interact tsg_io GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(properties "")
  if(arg_THREADS)
    list(APPEND properties LABELS threads)
    add_dependencies(tsg_threaded_tests ${name})
  endif()
  if(arg_OPENGL)
    list(APPEND properties ENVIRONMENT LSAN_OPTIONS=detect_leaks=0)
  endif()
  if(properties)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# The layout of every tracked C++ and CUDA file (.clang-format, tools/format.sh), checked once,
# in the build without sanitizers.
if(NOT TSG_SANITIZE)
  add_test(NAME clang_format COMMAND ${PROJECT_SOURCE_DIR}/tools/format.sh --check)
endif()

tsg_test(tsg_core_tests
  core/test_adjacency.cpp
  core/test_cell_grid.cpp
  core/test_philox.cpp
  core/test_physics.cpp
  core/test_simulation.cpp
  core/test_skin_tuner.cpp
  core/test_validation.cpp)

tsg_test(tsg_backend_tests
  backends/test_closed_form.cpp
  backends/test_determinism.cpp
  backends/test_cuda_bodies.cpp
  backends/test_block_factor.cpp
  backends/test_overdamped.cpp
  backends/test_parity.cpp
  backends/test_cpu_lanes.cpp
  backends/test_lammps_ranks.cpp
  backends/test_spring_types.cpp)
target_compile_definitions(tsg_backend_tests PRIVATE
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
# The lammps backend on 2 ranks (2 cores, oversubscribed where there are fewer): its suites of
# the program above, and 1 against 2 ranks (test_lammps_ranks.cpp). Open MPI refuses root
# unless told (CI's containers run as root).
if(TSG_HAVE_LAMMPS)
  add_test(NAME lammps_2_ranks
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2
                   $<TARGET_FILE:tsg_backend_tests> --gtest_filter=*/lammps:*Lammps*)
  add_test(NAME lammps_2_ranks_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/backends/lammps_ranks_run.sh $<TARGET_FILE:tsg>
                   ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/cantilever.toml)
  set_tests_properties(lammps_2_ranks lammps_2_ranks_run PROPERTIES PROCESSORS 2 ENVIRONMENT
                       "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()

tsg_test(tsg_app_tests
  app/test_cli.cpp)
target_compile_definitions(tsg_app_tests PRIVATE TSG_BINARY="$<TARGET_FILE:tsg>"
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                           TSG_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
add_dependencies(tsg_app_tests tsg)

tsg_test(tsg_model_tests
  model/test_joints.cpp
  model/test_tensegrity.cpp)

tsg_test(tsg_scene_tests
  scene/test_hostile_input.cpp
  scene/test_scene.cpp)
target_compile_definitions(tsg_scene_tests PRIVATE
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                           TSG_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

tsg_test(tsg_session_tests THREADS
  session/test_hands_run.cpp
  session/test_live_run.cpp
  session/test_pacer.cpp
  session/test_run_to_end.cpp)
target_compile_definitions(tsg_session_tests PRIVATE
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

tsg_test(tsg_io_tests
  io/test_checkpoint.cpp
  io/test_trajectory.cpp)

tsg_test(tsg_measure_tests
  measure/test_bend.cpp
  measure/test_mechanics.cpp)

tsg_test(tsg_molecule_tests
  molecule/test_molecule.cpp)
target_compile_definitions(tsg_molecule_tests PRIVATE
                           TSG_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

tsg_test(tsg_interact_tests
  interact/test_hand_skeleton.cpp
  interact/test_particle_hand.cpp
  interact/test_haptic_rendering.cpp
  interact/test_tracking.cpp
  interact/test_twelite.cpp)
target_compile_definitions(tsg_interact_tests PRIVATE
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

tsg_test(tsg_view_tests THREADS OPENGL
  view/test_view.cpp)
target_link_libraries(tsg_view_tests PRIVATE tsg_view)
target_compile_definitions(tsg_view_tests PRIVATE
                           TSG_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# VR above the OpenXR API, and `tsg vr` end to end through Debian's loader against our test
# runtime (a module found through the manifest XR_RUNTIME_JSON names; tests/xr/runtime).
add_subdirectory(xr/runtime)
tsg_test(tsg_xr_tests OPENGL
  xr/test_xr.cpp
  xr/test_vr_runtime.cpp)
target_link_libraries(tsg_xr_tests PRIVATE tsg_xr nlohmann_json::nlohmann_json)
target_compile_definitions(tsg_xr_tests PRIVATE TSG_BINARY="$<TARGET_FILE:tsg>"
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                           TSG_XR_TEST_RUNTIME_JSON="${CMAKE_CURRENT_BINARY_DIR}/xr/runtime/tsg_test_runtime.json")
add_dependencies(tsg_xr_tests tsg tsg_xr_test_runtime)

# The network server: its codec and protocol pieces here; `tsg serve` end to end from a Python
# client on Debian's websockets and msgpack (tests/net/test_serve.py).
tsg_test(tsg_net_tests
  net/test_avatar_hands.cpp
  net/test_net.cpp)
target_link_libraries(tsg_net_tests PRIVATE tsg_net)
add_test(NAME net_python_client COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/net/test_serve.py)
set_tests_properties(net_python_client PROPERTIES
  ENVIRONMENT "TSG_BINARY=$<TARGET_FILE:tsg>;TSG_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples"
  TIMEOUT 600)
add_dependencies(tsg_net_tests tsg)

# Our trajectories and topologies read by the field's tools (docs/outputs.md): Debian's ASE,
# MDAnalysis and Biopython. Once, in the build without sanitizers (the writers' own tests,
# tests/io, run under them).
if(NOT TSG_SANITIZE)
  add_test(NAME outputs_readers
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/outputs/test_readers.py)
  set_tests_properties(outputs_readers PROPERTIES
    ENVIRONMENT "TSG_BINARY=$<TARGET_FILE:tsg>;TSG_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples"
    TIMEOUT 600)
endif()

# The Python module (docs/python.md): pytest from Debian on the interpreter the module was built
# for, with this build's package, one ctest test per file so that they run side by side. pytest
# exits 5 when it collects no test, which fails the test. test_examples.py runs every script of
# examples/python. Not in the sanitizer builds (no module there: CMakeLists.txt).
if(TSG_HAVE_PYTHON)
  foreach(name test_parameters test_simulation test_lab test_examples test_install)
    add_test(NAME python_${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/${name}.py)
    set_tests_properties(python_${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TSG_BINARY=$<TARGET_FILE:tsg>;TSG_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples;TSG_BUILD_DIR=${CMAKE_BINARY_DIR}"
      TIMEOUT 900)
  endforeach()
endif()

# The plotting script (src/plot/tsg_plot.py) on this build's job JSON: PNG and SVG, and the
# figures' conventions checked on matplotlib's Axes (Debian's python3-matplotlib and pytest,
# required). Once, in the build without sanitizers: the C++ side of --plot is checked in
# tsg_app_tests, which every build runs.
if(NOT TSG_SANITIZE)
  add_test(NAME python_plot
           COMMAND ${TSG_PYTHON3} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_tsg_plot.py)
  set_tests_properties(python_plot PROPERTIES
    ENVIRONMENT "TSG_BINARY=$<TARGET_FILE:tsg>;TSG_PLOT_DIR=${PROJECT_SOURCE_DIR}/src/plot"
    TIMEOUT 600)
endif()

# The browser client (web/): its protocol module in Node, and the page in headless Chromium
# against tsg serve (skipped, exit 77, without Chromium). Registered where Node.js 20.19+ builds
# it (./tsg builds web/dist before the tests); once, in the build without sanitizers.
find_program(TSG_NODE node)
if(TSG_NODE AND NOT TSG_SANITIZE AND EXISTS ${PROJECT_SOURCE_DIR}/web/package.json)
  execute_process(COMMAND ${TSG_NODE} --version OUTPUT_VARIABLE node_version
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REGEX REPLACE "^v" "" node_version "${node_version}")
  if(node_version VERSION_GREATER_EQUAL 20.19)
    add_test(NAME web_protocol COMMAND ${TSG_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/protocol.test.mjs)
    add_test(NAME web_browser_client COMMAND ${TSG_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/browser.test.mjs)
    set_tests_properties(web_browser_client PROPERTIES
      ENVIRONMENT "TSG_BINARY=$<TARGET_FILE:tsg>;TSG_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples;TSG_WEB_DIST=${PROJECT_SOURCE_DIR}/web/dist"
      SKIP_RETURN_CODE 77 TIMEOUT 300)
  else()
    message(STATUS "browser client tests: off (node ${node_version}; vite needs 20.19 or newer)")
  endif()
endif()
