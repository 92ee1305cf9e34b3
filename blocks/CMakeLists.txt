find_package(Eigen3 3.3 REQUIRED NO_MODULE)
formica_library(formica_blocks DEPS formica_engine Eigen3::Eigen)
