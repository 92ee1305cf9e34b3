# The MRDS VPL importer (docs/vpl-import.md): .mvpl projects and their gzip-compressed XML
# diagrams read with zlib and pugixml, written as Formica diagram and scenario files.
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)
formica_library(formica_vpl DEPS formica_sim PkgConfig::PUGIXML ZLIB::ZLIB)
