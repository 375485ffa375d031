# The Python module (docs/python.md): the package tensegrity laid out in build/<preset>/python,
# its pure-Python files copied from tensegrity/ beside the compiled core tensegrity/_core. That
# folder goes on PYTHONPATH (./tsg python --path); cmake --install puts the package into the
# prefix's site-packages (TSG_PYTHON_INSTALL_DIR).
set(tsg_python_dir ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(tsg_python MODULE
  convert.cpp
  errors.cpp
  lab.cpp
  module.cpp
  parameters.cpp
  simulation.cpp)
set_target_properties(tsg_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${tsg_python_dir}/tensegrity)
target_include_directories(tsg_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The bindings are glue (the work runs in the libraries): -O1 -g1 compiles them in less than half
# the time of -O3 -g (parameters.cpp: 18 s against 43 s on 2 cores), which CI's time limit needs.
target_compile_options(tsg_python PRIVATE -O1 -g1)
target_link_libraries(tsg_python PRIVATE tsg_lab tsg_session tsg_scene tsg_measure tsg_molecule
                      tsg_interact tsg_io tsg_backends tsg_model tsg_core)

set(tsg_python_sources __init__.py results.py scene_builder.py)
set(copied "")
foreach(f ${tsg_python_sources})
  add_custom_command(OUTPUT ${tsg_python_dir}/tensegrity/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             ${CMAKE_CURRENT_SOURCE_DIR}/tensegrity/${f} ${tsg_python_dir}/tensegrity/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tensegrity/${f})
  list(APPEND copied ${tsg_python_dir}/tensegrity/${f})
endforeach()
add_custom_target(tsg_python_package ALL DEPENDS ${copied})
add_dependencies(tsg_python tsg_python_package)
# The interpreter the module was built for: ./tsg python runs it.
file(WRITE ${tsg_python_dir}/interpreter "${Python_EXECUTABLE}\n")

if(Python_SITEARCH MATCHES "dist-packages")
  set(default_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)  # Debian
else()
  set(default_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
endif()
set(TSG_PYTHON_INSTALL_DIR ${default_dir} CACHE STRING
    "Where cmake --install puts the package tensegrity, under the prefix")
install(TARGETS tsg_python LIBRARY DESTINATION ${TSG_PYTHON_INSTALL_DIR}/tensegrity)
foreach(f ${tsg_python_sources})
  install(FILES tensegrity/${f} DESTINATION ${TSG_PYTHON_INSTALL_DIR}/tensegrity)
endforeach()
