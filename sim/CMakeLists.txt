pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
formica_library(formica_sim DEPS formica_blocks PkgConfig::ODE Threads::Threads)
# run.json records the version that made a run (sim::formica_version()).
target_compile_definitions(formica_sim PRIVATE FORMICA_VERSION="${PROJECT_VERSION}")
