# The layering test's own test (ctest -R layers_selftest): layers.cmake must fail on a tree that
# breaks each of its rules, naming each break, and pass on the same tree mended.
#   cmake -DLAYERS=<tests/layers.cmake> -DWORK=<scratch folder> -P tests/layers_selftest.cmake
cmake_minimum_required(VERSION 3.22)
set(_src ${WORK}/layers-selftest)
file(REMOVE_RECURSE ${_src})
file(WRITE ${_src}/core/a.h "#include <vector>\n")
file(WRITE ${_src}/world/world_step.cc "#include \"core/a.h\"\n")
file(WRITE ${_src}/docs/x.md "Fine.\n")
file(WRITE ${_src}/app/runs/r.h "#include \"core/a.h\"\n")
file(WRITE ${_src}/app/campaign/c.cc "#include \"app/runs/r.h\"\n#include \"app/report/p.h\"\n")
file(WRITE ${_src}/app/report/p.h "#include \"app/runs/r.h\"\n")

function(run_layers _expect_ok)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSRC=${_src} -P ${LAYERS}
                  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  set(_all "${_out}${_err}" PARENT_SCOPE)
  if(_expect_ok AND NOT _rc EQUAL 0)
    message(FATAL_ERROR "layers.cmake failed on a clean tree:\n${_out}${_err}")
  elseif(NOT _expect_ok AND _rc EQUAL 0)
    message(FATAL_ERROR "layers.cmake passed a broken tree:\n${_out}${_err}")
  endif()
endfunction()

run_layers(TRUE)
# Each rule broken once.
file(WRITE ${_src}/core/b.h "#include \"world/world_step.h\"\n")    # core may not depend on world
file(WRITE ${_src}/agent/c.cc "#include <dds/dds.h>\n")             # DDS outside transport/
file(APPEND ${_src}/world/world_step.cc "#include <fstream>\n")     # a step that writes files
file(APPEND ${_src}/docs/x.md "As issue 12 decided.\n")             # a tracker's number
file(WRITE ${_src}/app/d.cc "#include <bioforage.h>\nvoid F() { dds_write(1, 0); }\n")  # DDS in app/
file(WRITE ${_src}/world/CMakeLists.txt "target_link_libraries(w PUBLIC CycloneDDS::ddsc)\n")
file(APPEND ${_src}/app/report/p.h "#include \"app/campaign/spec.h\"\n")  # app/ against its direction
file(APPEND ${_src}/app/runs/r.h "#include \"app/report/p.h\"\n")
run_layers(FALSE)
foreach(_expect "core/b.h: #include \"world/world_step.h\"" "agent/c.cc: #include <dds/dds.h>"
                "world/world_step.cc: #include <fstream>" "docs/x.md: issue 12"
                "app/d.cc: #include <bioforage.h>" "app/d.cc: dds_write(" "world/CMakeLists.txt: links ddsc"
                "app/report/p.h: #include \"app/campaign/spec.h\" (app/report/ may not depend on app/campaign/)"
                "app/runs/r.h: #include \"app/report/p.h\" (app/runs/ may not depend on app/report/)")
  string(FIND "${_all}" "${_expect}" _at)
  if(_at LESS 0)
    message(FATAL_ERROR "layers.cmake did not name \"${_expect}\":\n${_all}")
  endif()
endforeach()
file(REMOVE ${_src}/core/b.h ${_src}/agent/c.cc ${_src}/app/d.cc ${_src}/world/CMakeLists.txt)
file(WRITE ${_src}/world/world_step.cc "#include \"core/a.h\"\n")
file(WRITE ${_src}/docs/x.md "As the tests decided.\n")
file(WRITE ${_src}/app/report/p.h "#include \"app/runs/r.h\"\n")
file(WRITE ${_src}/app/runs/r.h "#include \"core/a.h\"\n")
run_layers(TRUE)
file(REMOVE_RECURSE ${_src})
message(STATUS "layers_selftest: every rule caught when broken, a mended tree passes")
