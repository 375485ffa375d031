add_executable(tsg
  main.cpp
  output.cpp
  bench.cpp
  bend.cpp
  demo.cpp
  haptics.cpp
  keys.cpp
  machine.cpp
  mechanics.cpp
  pdb.cpp
  report.cpp
  thermal.cpp
  run.cpp
  view.cpp
  serve.cpp
  vr.cpp)
target_link_libraries(tsg PRIVATE tsg_backends tsg_model tsg_session tsg_scene tsg_measure tsg_molecule tsg_interact tsg_io tsg_view tsg_xr tsg_net tsg_lab CLI11::CLI11
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_definitions(tsg PRIVATE TSG_VERSION="${PROJECT_VERSION}"
                           TSG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                           TSG_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
                           TSG_WEB_DIR="${PROJECT_SOURCE_DIR}/web/dist")
