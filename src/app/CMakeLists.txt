add_executable(tsg
  main.cpp
  output.cpp
  bench.cpp
  bend.cpp
  demo.cpp
  gallery.cpp
  haptics.cpp
  keys.cpp
  machine.cpp
  mechanics.cpp
  pdb.cpp
  plot.cpp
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

# The figures (--plot, tsg report validation) are drawn by src/plot/tsg_plot.py with Debian's
# python3-matplotlib: copied next to tsg in the build tree, installed into share/tensegrity
# beside an installed tsg (app/plot.h finds it in both places).
include(GNUInstallDirs)
set(TSG_PLOT_SCRIPT ${PROJECT_SOURCE_DIR}/src/plot/tsg_plot.py)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/tsg_plot.py
                   COMMAND ${CMAKE_COMMAND} -E copy ${TSG_PLOT_SCRIPT} ${CMAKE_CURRENT_BINARY_DIR}/tsg_plot.py
                   DEPENDS ${TSG_PLOT_SCRIPT})
add_custom_target(tsg_plot_script DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/tsg_plot.py)
add_dependencies(tsg tsg_plot_script)
target_compile_definitions(tsg PRIVATE TSG_PYTHON3="${TSG_PYTHON3}"
                           TSG_PLOT_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/tensegrity/tsg_plot.py")
install(TARGETS tsg RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${TSG_PLOT_SCRIPT} DESTINATION ${CMAKE_INSTALL_DATADIR}/tensegrity)
