# sphbim::store — the sweep database: the one SQLite RAII wrapper, the schema and its
# migrations, and every SQL statement: the service's queue store and the .db writer of
# `sphbim sweep --out FILE.db`, and the reads the report makes of a .db file. Depends on
# io and the engine. Includes read "store/store.hpp".
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
if(SPHBIM_STATIC_CLI)  # the static sphbim links SQLite's archive (CMakeLists.txt)
  find_library(SPHBIM_SQLITE_ARCHIVE NAMES libsqlite3.a HINTS ${SQLITE_LIBRARY_DIRS} REQUIRED)
  set_property(TARGET PkgConfig::SQLITE PROPERTY INTERFACE_LINK_LIBRARIES ${SPHBIM_SQLITE_ARCHIVE})
endif()

add_library(sphbim_store
  src/sqlite.cpp
  src/file_lock.cpp
  src/schema.cpp
  src/store.cpp
  src/points.cpp
  src/sweep_database.cpp)
add_library(sphbim::store ALIAS sphbim_store)
target_include_directories(sphbim_store PUBLIC include)
target_link_libraries(sphbim_store
  PUBLIC sphbim::io sphbim::engine PkgConfig::SQLITE Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json sphbim::warnings)
