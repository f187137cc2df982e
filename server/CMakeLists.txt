# The edge, in layers: engine <- io <- store <- report <- {cli, service}.
#   io       JSON <-> engine structs: scene and sweep codecs, result tables
#   store    the sweep database: SQLite wrapper, schema, every SQL statement
#   report   cost model, Pareto fronts, figures, from a sweep's rows
#   cli      the `sphbim` command line
#   service  the worker pool, the HTTP API and `sphbim-server`
# A layer is one folder, <layer>/include/<layer>/ (public headers, included as
# "<layer>/name.hpp") and <layer>/src/. Each target exposes only its own include root and links
# exactly the layers it includes, so an include against the layers does not compile;
# scripts/check-layers checks the edges of the build graph and the include lines.
add_subdirectory(io)
add_subdirectory(store)
add_subdirectory(report)
add_subdirectory(cli)
if(SPHBIM_BUILD_SERVICE)
  add_subdirectory(service)
endif()
