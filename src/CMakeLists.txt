# One library per layer; the arrows only point down (docs/architecture.md).
add_library(tsg_core
  core/environment.cpp
  core/parameters.cpp
  core/simulation.cpp
  core/system.cpp
  core/units.cpp)
target_include_directories(tsg_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Code on AVX-512 chosen at run time: SOURCE (NAME_avx512.cpp) added to TARGET, compiled alone
# with -mavx512f and without fused multiply-adds, so that it rounds as the scalar code does (and
# -fno-math-errno: its square roots are instructions, of numbers that are never negative);
# CALLER (the file that asks the processor) told by the definition DEFINE. (GCC 12 warns of
# uninitialised values inside its own AVX-512 headers, bug 105593: those warnings are off there.)
function(tsg_avx512_source target source caller define)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    target_sources(${target} PRIVATE ${source})
    set_source_files_properties(${source} PROPERTIES COMPILE_OPTIONS
      "-mavx512f;-ffp-contract=off;-fno-math-errno;-Wno-uninitialized;-Wno-maybe-uninitialized")
    set_property(SOURCE ${caller} APPEND PROPERTY COMPILE_DEFINITIONS ${define})
  endif()
endfunction()

# The overdamped dynamics' step, which the host backends and the lammps backend's fix share;
# its springs and factorisation on eight lanes with AVX-512 (backends/overdamped_lanes.h,
# block_factor.h), every lane rounding as one lane alone does (no fused multiply-adds anywhere).
add_library(tsg_overdamped STATIC
  backends/block_factor.cpp
  backends/overdamped.cpp)
target_link_libraries(tsg_overdamped PUBLIC tsg_core PRIVATE OpenMP::OpenMP_CXX Eigen3::Eigen)
tsg_avx512_source(tsg_overdamped backends/block_factor_avx512.cpp backends/block_factor.cpp
                  TSG_BLOCK_FACTOR_AVX512)
tsg_avx512_source(tsg_overdamped backends/overdamped_avx512.cpp backends/overdamped.cpp
                  TSG_OVERDAMPED_AVX512)
set_property(SOURCE backends/block_factor.cpp backends/overdamped.cpp APPEND PROPERTY
             COMPILE_OPTIONS -ffp-contract=off)

add_library(tsg_backends
  backends/cpu.cpp
  backends/reference.cpp
  backends/registry.cpp
  backends/cpu_lanes.cpp)
target_link_libraries(tsg_backends PUBLIC tsg_core tsg_overdamped
                      PRIVATE OpenMP::OpenMP_CXX Eigen3::Eigen)
# The cpu backend's spring gather on AVX-512 (backends/cpu_lanes.h).
tsg_avx512_source(tsg_backends backends/cpu_lanes_avx512.cpp backends/cpu_lanes.cpp
                  TSG_CPU_LANES_AVX512)
if(TSG_HAVE_CUDA)
  # --fmad=false: no fused multiply-adds, so the device rounds as the cpu backend does.
  target_sources(tsg_backends PRIVATE backends/cuda.cu)
  target_compile_definitions(tsg_backends PUBLIC TSG_HAVE_CUDA)
  target_compile_options(tsg_backends PRIVATE
                         $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false --expt-relaxed-constexpr>)
  set_target_properties(tsg_backends PROPERTIES CUDA_RUNTIME_LIBRARY Static)
  target_link_libraries(tsg_backends PRIVATE CUDA::cudart_static)
endif()

if(TSG_HAVE_LAMMPS)
  # LAMMPS's headers include fmt/format.h, which Debian does not ship for them:
  # backends/lammps/compat declares the little they name (its first include folder).
  add_library(tsg_lammps STATIC
    backends/lammps/atoms.cpp
    backends/lammps/bond_tsg_spring.cpp
    backends/lammps/collective.cpp
    backends/lammps/fix_tsg_update.cpp
    backends/lammps/instance.cpp
    backends/lammps/lammps_backend.cpp
    backends/lammps/pair_tsg_contact.cpp
    backends/lammps/spring_types.cpp
    backends/lammps/ranks.cpp
    backends/lammps/screen.cpp)
  target_include_directories(tsg_lammps BEFORE PRIVATE
                             ${CMAKE_CURRENT_SOURCE_DIR}/backends/lammps/compat)
  target_link_libraries(tsg_lammps PUBLIC tsg_core PRIVATE tsg_overdamped LAMMPS::lammps MPI::MPI_CXX)
  target_sources(tsg_backends PRIVATE backends/lammps.h)
  target_compile_definitions(tsg_backends PUBLIC TSG_HAVE_LAMMPS)
  target_link_libraries(tsg_backends PUBLIC tsg_lammps)
endif()

add_library(tsg_model
  model/centre_line.cpp
  model/chain_swarm.cpp
  model/joint.cpp
  model/placement.cpp
  model/spring_compound.cpp
  model/tensegrity.cpp)
target_link_libraries(tsg_model PUBLIC tsg_core)

add_library(tsg_molecule
  molecule/kmeans.cpp
  molecule/molecule_model.cpp
  molecule/structure.cpp)
target_link_libraries(tsg_molecule PUBLIC tsg_model tsg_core PRIVATE ZLIB::ZLIB)

add_library(tsg_interact
  interact/grab.cpp
  interact/hand_haptics.cpp
  interact/hand_skeleton.cpp
  interact/haptic_device.cpp
  interact/haptic_rendering.cpp
  interact/particle_hand.cpp
  interact/procedural_hand.cpp
  interact/tracking.cpp
  interact/twelite.cpp)
target_link_libraries(tsg_interact PUBLIC tsg_io tsg_core)

add_library(tsg_scene
  scene/key_docs.cpp
  scene/molecule_object.cpp
  scene/object_types.cpp
  scene/scene.cpp
  scene/scene_spec.cpp
  scene/scene_topology.cpp
  scene/spring_compound_object.cpp
  scene/step_advice.cpp
  scene/tensegrity_object.cpp
  scene/toml_table.cpp)
target_link_libraries(tsg_scene PUBLIC tsg_model tsg_core tsg_interact tsg_io PRIVATE tsg_measure tsg_molecule
                      tomlplusplus::tomlplusplus)
# ParsedScene::Parts holds types of scene.cpp's anonymous namespace: compiled as an included
# file in a unity batch, GCC would warn (-Wsubobject-linkage), so it is compiled alone.
set_source_files_properties(scene/scene.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

add_library(tsg_measure
  measure/baseline.cpp
  measure/bend.cpp
  measure/calibrate.cpp
  measure/creep.cpp
  measure/fit.cpp
  measure/linear.cpp
  measure/parity.cpp
  measure/stability.cpp
  measure/superpose.cpp
  measure/sweep.cpp
  measure/thermal.cpp)
target_link_libraries(tsg_measure PUBLIC tsg_model tsg_core Eigen3::Eigen)

# What runs a scene over time, between scene and the front-ends (docs/architecture.md): scene
# runs, hands, the live worker, the clock and pacer, the headless run and the hands replay.
add_library(tsg_session
  session/clock.cpp
  session/hands_replay.cpp
  session/hands_run.cpp
  session/live_parameters.cpp
  session/live_run.cpp
  session/pacer.cpp
  session/run_to_end.cpp
  session/scene_backend.cpp
  session/scene_run.cpp)
target_link_libraries(tsg_session PUBLIC tsg_scene tsg_measure tsg_interact tsg_io tsg_core
                      PRIVATE tsg_backends Threads::Threads)

add_library(tsg_io
  io/atomic_file.cpp
  io/checkpoint.cpp
  io/dcd_trajectory.cpp
  io/topology.cpp
  io/trajectory.cpp
  io/xyz_trajectory.cpp)
target_link_libraries(tsg_io PUBLIC tsg_core nlohmann_json::nlohmann_json)

# The viewer (docs/viewer.md): renderer, camera, panel, window and headless rendering. Nothing
# below depends on it.
add_library(tsg_view
  view/annotations.cpp
  view/appearance.cpp
  view/camera.cpp
  view/events.cpp
  view/headless.cpp
  view/image.cpp
  view/panel.cpp
  view/picture_overlay.cpp
  view/render.cpp
  view/renderer.cpp
  view/scale_bar.cpp
  view/video.cpp
  view/view_session.cpp
  view/viewer.cpp)
target_link_libraries(tsg_view PUBLIC tsg_session tsg_scene tsg_measure tsg_io tsg_core
                      PRIVATE tsg_backends PkgConfig::epoxy glfw PkgConfig::imgui PNG::PNG
                      Threads::Threads)

# VR (docs/vr.md): OpenXR through Debian's loader, the OpenGL binding on the viewer's GLX
# context. Nothing below depends on it.
add_library(tsg_xr
  xr/controls.cpp
  xr/frame_budget.cpp
  xr/hand_tracking.cpp
  xr/headset_hands.cpp
  xr/openxr_session.cpp
  xr/room.cpp
  xr/stereo.cpp
  xr/vr_panel.cpp
  xr/vr_run.cpp)
target_link_libraries(tsg_xr PUBLIC tsg_view tsg_session tsg_interact OpenXR::headers
                      PRIVATE tsg_backends OpenXR::openxr_loader PkgConfig::epoxy glfw PkgConfig::imgui X11::X11
                      Threads::Threads)

# The network server (docs/network.md): NanoVer's protocol, WebSocket and MessagePack of our own
# on POSIX sockets. Nothing below depends on it.
add_library(tsg_net
  net/avatar_hands.cpp
  net/discovery.cpp
  net/msgpack.cpp
  net/nanover.cpp
  net/server.cpp
  net/websocket.cpp)
target_link_libraries(tsg_net PUBLIC tsg_view tsg_session tsg_scene tsg_io tsg_core
                      PRIVATE tsg_lab tsg_measure Threads::Threads nlohmann_json::nlohmann_json)

# The mechanics lab's jobs as JSON documents, for the command line and Python alike.
add_library(tsg_lab
  lab/lab_jobs.cpp
  lab/thermal_job.cpp)
target_link_libraries(tsg_lab PUBLIC tsg_measure tsg_io tsg_core nlohmann_json::nlohmann_json)

add_subdirectory(app)
if(TSG_HAVE_PYTHON)
  add_subdirectory(python)
endif()
