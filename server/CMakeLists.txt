# The edge: JSON codec (io), the command line (cli) and the HTTP sweep service (service).
add_subdirectory(io)
add_subdirectory(report)
add_subdirectory(cli)
if(SPHBIM_BUILD_SERVICE)
  add_subdirectory(service)
endif()
