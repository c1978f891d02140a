# The Python package `hpsim`: the extension module _hpsim over the library, and the
# pure-Python part beside it. In the build tree it is build/python/hpsim (PYTHONPATH=
# build/python); `cmake --install` puts it in HPSIM_PYTHON_INSTALL_DIR under the prefix.
# NO_EXTRAS: no link-time optimization, which only slows the build of a thin binding.
pybind11_add_module(_hpsim MODULE NO_EXTRAS module.cpp)
target_link_libraries(_hpsim PRIVATE hpsim)
target_compile_options(_hpsim PRIVATE ${HPSIM_WARNINGS})
set(HPSIM_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/hpsim)
set_target_properties(_hpsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HPSIM_PYTHON_PACKAGE_DIR})

# The pure-Python files, copied beside the module whenever they change.
set(HPSIM_PYTHON_SOURCES __init__.py __init__.pyi py.typed)
set(copied)
foreach(file ${HPSIM_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${HPSIM_PYTHON_PACKAGE_DIR}/${file}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/hpsim/${file}
                             ${HPSIM_PYTHON_PACKAGE_DIR}/${file}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hpsim/${file})
  list(APPEND copied ${HPSIM_PYTHON_PACKAGE_DIR}/${file})
endforeach()
add_custom_target(hpsim_python_package ALL DEPENDS ${copied})
add_dependencies(_hpsim hpsim_python_package)

# Installed: the package finds the library in <prefix>/lib through its RPATH.
file(RELATIVE_PATH libraries_from_package
     ${CMAKE_INSTALL_PREFIX}/${HPSIM_PYTHON_INSTALL_DIR}/hpsim
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(_hpsim PROPERTIES INSTALL_RPATH "$ORIGIN/${libraries_from_package}")
install(TARGETS _hpsim LIBRARY DESTINATION ${HPSIM_PYTHON_INSTALL_DIR}/hpsim)
list(TRANSFORM HPSIM_PYTHON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/hpsim/)
install(FILES ${HPSIM_PYTHON_SOURCES} DESTINATION ${HPSIM_PYTHON_INSTALL_DIR}/hpsim)
