# The edge: JSON codec (io), the command line (cli) and the HTTP sweep service (service).
# Each layer keeps its public headers in <layer>/include/<layer>/ and its sources in <layer>/src/.
# For now every server target sees every layer's headers (as it saw server/ before); the
# layers' own include roots replace this once the cycles between them are gone.
add_library(sphbim_server_headers INTERFACE)
target_include_directories(sphbim_server_headers INTERFACE
  io/include store/include report/include cli/include service/include)

add_subdirectory(io)
add_subdirectory(store)
add_subdirectory(report)
add_subdirectory(cli)
if(SPHBIM_BUILD_SERVICE)
  add_subdirectory(service)
endif()
