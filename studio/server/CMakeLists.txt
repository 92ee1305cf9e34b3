formica_library(formica_studio DEPS formica_sim PkgConfig::HTTPLIB Threads::Threads)
