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
