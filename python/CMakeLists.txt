# The Python module `deburr` (pybind11): single passes, batches of
# chromosomes on the threads backend, Table 1, the settings and read-only
# views of results files. A front end like cli/: it calls service/ and api/.
# Built into ${PROJECT_BINARY_DIR}/python, importable with
# PYTHONPATH=build/python (docs/PYTHON.md).

# An uninstrumented Python cannot load a sanitized module, so the sanitized
# and fuzzing builds leave the module and its tests out.
if(DEBURR_SANITIZE OR DEBURR_BUILD_FUZZERS)
  return()
endif()

# Debian's Python 3, which the tests and examples run: a python3 found first
# on PATH (a virtual environment, pyenv) may be another version without
# numpy. DEBURR_PYTHON chooses another.
set(DEBURR_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python the deburr module is built for")
set(Python_EXECUTABLE ${DEBURR_PYTHON})
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)

# The module links the static libraries of the layers into a shared object,
# so their code must be position independent. (Results do not change: the
# code is the same arithmetic, and the CLI links the same objects.)
set_target_properties(deburr_core deburr_optimizer deburr_storage deburr_service deburr_api
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

# NO_EXTRAS: no link-time optimisation (nothing to gain in thin binding code)
# and no stripping.
pybind11_add_module(deburr_python NO_EXTRAS
  arguments.cpp
  errors.cpp
  json_objects.cpp
  layout.cpp
  module.cpp
  passes.cpp
  results_view.cpp
)
set_target_properties(deburr_python PROPERTIES
  OUTPUT_NAME deburr
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(deburr_python PRIVATE deburr_api deburr_service nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(deburr_python PRIVATE DEBURR_VERSION="${PROJECT_VERSION}")
deburr_include_root(deburr_python python)
target_compile_options(deburr_python PRIVATE ${DEBURR_WARNINGS})

# The tests (tests/python/) and the examples' runs, with pytest.
if(DEBURR_BUILD_TESTS)
  set(tests_dir ${PROJECT_SOURCE_DIR}/tests/python)
  set(test_environment
    PYTHONPATH=${PROJECT_BINARY_DIR}/python
    PYTHONDONTWRITEBYTECODE=1
    DEBURR_CLI=$<TARGET_FILE:deburr>
    DEBURR_SOURCE_DIR=${PROJECT_SOURCE_DIR})
  foreach(name Passes Results Errors Examples)
    string(TOLOWER ${name} file)
    add_test(NAME Python.${name}
             COMMAND ${DEBURR_PYTHON} -m pytest -q -p no:cacheprovider ${tests_dir}/test_${file}.py
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${test_environment}")
  endforeach()
endif()
