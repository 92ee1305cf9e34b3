pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
formica_library(formica_sim DEPS formica_blocks PkgConfig::ODE Threads::Threads)
