# Every dependency is a Debian package found with find_package; nothing is vendored or fetched.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)          # libeigen3-dev
find_package(Ceres 2.1 REQUIRED)                      # libceres-dev
find_package(NLopt REQUIRED)                          # libnlopt-cxx-dev
find_package(Boost 1.74 REQUIRED)                     # libboost-dev (Spirit X3, header only)
find_package(tomlplusplus REQUIRED)                   # libtomlplusplus-dev (io: scene files)
find_package(nlohmann_json 3 REQUIRED)                # nlohmann-json3-dev (io: JSON outputs)
if(STICKSLIP_BUILD_CLI OR STICKSLIP_BUILD_TESTS)
  find_package(CLI11 REQUIRED)                        # libcli11-dev
endif()

# The Python module: Debian's interpreter, given explicitly (the python3 first on PATH may be
# another one, without numpy), and Debian's pybind11 (pybind11-dev, python3-dev, python3-numpy).
set(STICKSLIP_PYTHON_FOUND OFF)
if(STICKSLIP_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the Python module is built for")
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    set(STICKSLIP_PYTHON_FOUND ON)
  else()
    message(WARNING "pybind11 or the Python headers not found: the Python module is not built (install pybind11-dev python3-dev python3-numpy)")
  endif()
endif()
