# The one version number of sphbim: the project's, the engine's (engine_version(), stored with
# every result) and the installed package's. Read by the top-level CMakeLists.txt before its
# project() and by engine/CMakeLists.txt, which also builds alone.
set(SPHBIM_VERSION 0.4.0)
