# Writes the version header with the git revision of the working tree now (run at every build by the
# thicket_version target, so that --version and the files' creator name the commit the binary was built
# from); configure_file leaves the header untouched when nothing changed, so nothing recompiles.
#   cmake -DSOURCE_DIR=... -DINPUT=version.h.in -DOUTPUT=version.h -DPROJECT_VERSION=x.y.z -P write_version.cmake
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE THICKET_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT THICKET_GIT_REVISION)
  set(THICKET_GIT_REVISION "unknown")
endif()
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE THICKET_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(THICKET_GIT_DIRTY)
  set(THICKET_GIT_REVISION "${THICKET_GIT_REVISION}+changes")
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
