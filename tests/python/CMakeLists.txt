# Python binding tests (pytest), the Python examples and the binding benchmark.
#
# Every test runs /usr/bin/python3 (Debian's interpreter, which sees
# python3-numpy, python3-pytest and python3-matplotlib) with
#   ROVER_MDP_LIBRARY = the library just built,
#   PYTHONPATH        = bindings/python of the source tree.

set(ROVER_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter for the binding tests")

if(NOT EXISTS "${ROVER_PYTHON}")
  message(STATUS "rover-mdp: ${ROVER_PYTHON} not found; Python binding tests disabled")
  return()
endif()

set(_py_src "${PROJECT_SOURCE_DIR}/bindings/python")
set(_py_env
  "ROVER_MDP_LIBRARY=$<TARGET_FILE:rover-mdp>"
  "PYTHONPATH=${_py_src}"
  "PYTHONDONTWRITEBYTECODE=1"
  "MPLBACKEND=Agg")

# Is a real gymnasium importable by this interpreter? The plain run then
# checks the gymnasium code path; without it, the plain run checks the
# stand-alone path and a second run uses the test-only stand-in.
execute_process(COMMAND "${ROVER_PYTHON}" -c "import gymnasium"
  RESULT_VARIABLE _gym_import_rc OUTPUT_QUIET ERROR_QUIET)
if(_gym_import_rc EQUAL 0)
  set(_expect_gym 1)
else()
  set(_expect_gym 0)
endif()

# pytest exits with 5 when it collects no tests; any non-zero exit fails the
# CTest test, and the regular expression guards against a run that passes
# with nothing in it.
set(_pytest "${ROVER_PYTHON}" -m pytest -p no:cacheprovider -q -rs --strict-markers)

add_test(NAME python-pytest
  COMMAND ${_pytest} "${CMAKE_CURRENT_SOURCE_DIR}"
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
# The benchmark test compares the binding with the command when both are built.
set(_py_cli_env "")
if(TARGET rover-mdp-cli)
  set(_py_cli_env ";ROVER_MDP_CLI=$<TARGET_FILE:rover-mdp-cli>")
endif()
set_tests_properties(python-pytest PROPERTIES
  ENVIRONMENT "${_py_env};ROVER_EXPECT_GYMNASIUM=${_expect_gym}${_py_cli_env}"
  FAIL_REGULAR_EXPRESSION "no tests ran;collected 0 items"
  TIMEOUT 900
  LABELS "python")

if(NOT _expect_gym)
  add_test(NAME python-gymnasium-standin
    COMMAND ${_pytest}
      "${CMAKE_CURRENT_SOURCE_DIR}/test_env.py"
      "${CMAKE_CURRENT_SOURCE_DIR}/test_vector_env.py"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(python-gymnasium-standin PROPERTIES
    ENVIRONMENT "ROVER_MDP_LIBRARY=$<TARGET_FILE:rover-mdp>;PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/gym_standin:${_py_src};PYTHONDONTWRITEBYTECODE=1;ROVER_EXPECT_GYMNASIUM=1"
    FAIL_REGULAR_EXPRESSION "no tests ran;collected 0 items"
    TIMEOUT 600
    LABELS "python")
endif()

# The real Gymnasium (1.4.0, pure Python, in ../shared/third_party/gymnasium
# next to the source tree; see its README): its check_env, make_vec and vector
# wrappers run against the binding, with the environment tests, in CI too.
set(ROVER_GYMNASIUM_PATH "${PROJECT_SOURCE_DIR}/../shared/third_party/gymnasium"
  CACHE PATH "A Gymnasium source tree (its gymnasium/ package and stubs/) for the python-gymnasium test")
if(EXISTS "${ROVER_GYMNASIUM_PATH}/gymnasium/__init__.py")
  add_test(NAME python-gymnasium
    COMMAND ${_pytest}
      "${CMAKE_CURRENT_SOURCE_DIR}/test_gymnasium_real.py"
      "${CMAKE_CURRENT_SOURCE_DIR}/test_gymnasium_wrappers.py"
      "${CMAKE_CURRENT_SOURCE_DIR}/test_env.py"
      "${CMAKE_CURRENT_SOURCE_DIR}/test_vector_env.py"
      "${CMAKE_CURRENT_SOURCE_DIR}/test_copy.py"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(python-gymnasium PROPERTIES
    ENVIRONMENT "ROVER_MDP_LIBRARY=$<TARGET_FILE:rover-mdp>;PYTHONPATH=${ROVER_GYMNASIUM_PATH}:${ROVER_GYMNASIUM_PATH}/stubs:${_py_src};PYTHONDONTWRITEBYTECODE=1;ROVER_EXPECT_GYMNASIUM=1"
    FAIL_REGULAR_EXPRESSION "no tests ran;collected 0 items;SKIPPED"
    TIMEOUT 600
    LABELS "python")
else()
  message(STATUS "rover-mdp: no Gymnasium source at ${ROVER_GYMNASIUM_PATH}; python-gymnasium test disabled")
endif()

# Type annotations: Debian's mypy over the package (its settings are in
# bindings/python/pyproject.toml) and over the examples, as a user's code
# that imports the typed package (py.typed).
execute_process(COMMAND "${ROVER_PYTHON}" -c "import mypy"
  RESULT_VARIABLE _mypy_import_rc OUTPUT_QUIET ERROR_QUIET)
if(_mypy_import_rc EQUAL 0)
  add_test(NAME python-mypy
    COMMAND "${ROVER_PYTHON}" -m mypy --config-file "${_py_src}/pyproject.toml"
      --cache-dir "${CMAKE_CURRENT_BINARY_DIR}/mypy-cache"
      "${_py_src}/rover_mdp"
      "${PROJECT_SOURCE_DIR}/examples/python/q_learning.py"
      "${PROJECT_SOURCE_DIR}/examples/python/vector_training.py"
      "${PROJECT_SOURCE_DIR}/examples/python/planner.py"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(python-mypy PROPERTIES
    ENVIRONMENT "MYPYPATH=${_py_src}"
    TIMEOUT 300
    LABELS "lint")
else()
  message(STATUS "rover-mdp: mypy not importable by ${ROVER_PYTHON} (Debian package mypy); python-mypy test disabled")
endif()

# `pip install ./bindings/python` offline in a fresh venv, as docs/python.md says.
execute_process(COMMAND "${ROVER_PYTHON}" -c "import venv, ensurepip, setuptools, wheel"
  RESULT_VARIABLE _venv_import_rc OUTPUT_QUIET ERROR_QUIET)
if(_venv_import_rc EQUAL 0)
  set(_pip_gym "")
  if(EXISTS "${ROVER_GYMNASIUM_PATH}/gymnasium/__init__.py")
    set(_pip_gym "${ROVER_GYMNASIUM_PATH}")
  endif()
  add_test(NAME python-pip-install
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/pip_install_check.sh" "${PROJECT_SOURCE_DIR}"
      "$<TARGET_FILE:rover-mdp>" "${CMAKE_CURRENT_BINARY_DIR}/pip-install" "${PROJECT_VERSION}" ${_pip_gym})
  # Labelled "install", not "python": it tests a build product (the sanitizer
  # runs of the bindings leave it out, as they do the other install tests).
  set_tests_properties(python-pip-install PROPERTIES
    TIMEOUT 300
    LABELS "install")
else()
  message(STATUS "rover-mdp: python3-venv, python3-pip, python3-setuptools or python3-wheel missing; python-pip-install test disabled")
endif()

# Examples.
set(_examples "${PROJECT_SOURCE_DIR}/examples/python")
add_test(NAME python-example-quickstart
  COMMAND "${ROVER_PYTHON}" "${_examples}/quickstart.py" --quick)
add_test(NAME python-example-gym-loop
  COMMAND "${ROVER_PYTHON}" "${_examples}/gym_loop.py" --quick)
add_test(NAME python-example-plots
  COMMAND "${ROVER_PYTHON}" "${_examples}/plots.py" "${CMAKE_CURRENT_BINARY_DIR}/plots")
add_test(NAME python-example-model-anatomy
  COMMAND "${ROVER_PYTHON}" "${_examples}/model_anatomy.py" --quick)
set_tests_properties(python-example-quickstart python-example-gym-loop python-example-plots
  python-example-model-anatomy PROPERTIES
  ENVIRONMENT "${_py_env}"
  TIMEOUT 600
  LABELS "python;example")
# The examples a user starts from (README.md, docs/python.md): tabular Q-learning on RoverEnv,
# a vector-env training loop, a planner on the copyable simulator state.
add_test(NAME python-example-q-learning
  COMMAND "${ROVER_PYTHON}" "${_examples}/q_learning.py" --quick)
add_test(NAME python-example-vector-training
  COMMAND "${ROVER_PYTHON}" "${_examples}/vector_training.py" --quick)
add_test(NAME python-example-planner
  COMMAND "${ROVER_PYTHON}" "${_examples}/planner.py" --quick)
set_tests_properties(python-example-q-learning python-example-vector-training python-example-planner PROPERTIES
  ENVIRONMENT "${_py_env}"
  TIMEOUT 300
  LABELS "python;example")
if(EXISTS "${ROVER_GYMNASIUM_PATH}/gymnasium/__init__.py")
  # The same loop through gymnasium.make_vec.
  add_test(NAME python-example-vector-training-gymnasium
    COMMAND "${ROVER_PYTHON}" "${_examples}/vector_training.py" --quick)
  set_tests_properties(python-example-vector-training-gymnasium PROPERTIES
    ENVIRONMENT "ROVER_MDP_LIBRARY=$<TARGET_FILE:rover-mdp>;PYTHONPATH=${ROVER_GYMNASIUM_PATH}:${ROVER_GYMNASIUM_PATH}/stubs:${_py_src};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300
    LABELS "python;example")
endif()
# The PPO baseline (docs/benchmark.md) at a tiny size: it checks that the
# example runs, it measures nothing; skipped (exit 77) without torch.
add_test(NAME python-example-ppo
  COMMAND "${ROVER_PYTHON}" "${_examples}/ppo.py" --quick --quiet --out-dir "${CMAKE_CURRENT_BINARY_DIR}/ppo")
set_tests_properties(python-example-ppo PROPERTIES
  ENVIRONMENT "${_py_env}"
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  LABELS "python;example")
add_test(NAME python-example-solver-plots
  COMMAND "${ROVER_PYTHON}" "${_examples}/solver_plots.py" "${CMAKE_CURRENT_BINARY_DIR}/solver-plots" --quick)
set_tests_properties(python-example-solver-plots PROPERTIES
  ENVIRONMENT "${_py_env}"
  TIMEOUT 300
  LABELS "python;example")

# The C side of the evaluation benchmark, and a smoke run of the benchmark
# script (tiny sizes: it checks that the script works, it measures nothing).
add_executable(rover-mdp-bench-evaluate bench_evaluate.c)
target_link_libraries(rover-mdp-bench-evaluate PRIVATE rover-mdp)
add_test(NAME python-bench-smoke
  COMMAND "${ROVER_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/bench_python.py" --quick
    --c-bench "$<TARGET_FILE:rover-mdp-bench-evaluate>")
set_tests_properties(python-bench-smoke PROPERTIES
  ENVIRONMENT "${_py_env}"
  TIMEOUT 600
  LABELS "python;bench")
