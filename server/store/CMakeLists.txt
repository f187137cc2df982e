# sphbim::store — the sweep database: the one SQLite RAII wrapper, the schema and its
# migrations, and every SQL statement: the service's queue store and the .db writer of
# `sphbim sweep --out FILE.db`. Includes read "store/store.hpp".
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)

add_library(sphbim_store
  src/sqlite.cpp
  src/schema.cpp
  src/store.cpp
  src/points.cpp
  src/sweep_database.cpp)
add_library(sphbim::store ALIAS sphbim_store)
target_link_libraries(sphbim_store
  PUBLIC sphbim_server_headers sphbim::io sphbim::engine PkgConfig::SQLITE Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json sphbim::warnings)
