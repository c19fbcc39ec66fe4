# The layering rule, checked on every build's tests (ctest -R layers): each folder includes only
# project headers of the layers it may depend on, only transport/ includes, calls or links Cyclone
# DDS (and its generated <bioforage.h>), the steps are pure, and no text cites a tracker's issue
# number.
#   cmake -DSRC=<checkout> -P tests/layers.cmake
cmake_minimum_required(VERSION 3.22)
# Layer -> what it may include besides itself (node mains: the layer's main.cc, and node.cc, the
# agent's adapter made reusable for other controllers' mains, also get transport/ and process/,
# because they are the layer's DDS adapter).
set(_allowed_core "")
set(_allowed_transport "core")
set(_allowed_process "core")
set(_allowed_world "core")
set(_allowed_agent "core")
set(_allowed_supervisor "core")
set(_allowed_viz "core")
set(_allowed_app "core;transport;process;world;agent;supervisor;viz")
set(_layers core transport process world agent supervisor viz app)

set(_problems "")
# Each line of FILE (shown as REL) holding PATTERN is a problem: "REL: what matched (WHY)".
function(flag_matches _file _rel _pattern _why)
  file(STRINGS ${_file} _lines REGEX "${_pattern}")
  foreach(_line ${_lines})
    string(REGEX MATCH "${_pattern}" _what "${_line}")
    string(REGEX REPLACE "^[^A-Za-z0-9_]+" "" _what "${_what}")  # the boundary a pattern needs
    list(APPEND _problems "${_rel}: ${_what} (${_why})")
  endforeach()
  set(_problems ${_problems} PARENT_SCOPE)
endfunction()
foreach(_layer ${_layers})
  file(GLOB_RECURSE _files ${SRC}/${_layer}/*.h ${SRC}/${_layer}/*.cc)
  foreach(_file ${_files})
    file(RELATIVE_PATH _rel ${SRC} ${_file})
    set(_allowed ${_layer} ${_allowed_${_layer}})
    get_filename_component(_fname ${_file} NAME)
    if(_fname STREQUAL "main.cc" OR _fname STREQUAL "node.cc")
      list(APPEND _allowed transport process)
    endif()
    file(STRINGS ${_file} _includes REGEX "^#include [\"<]")
    foreach(_inc ${_includes})
      if(_inc MATCHES "^#include \"([a-z_]+)/")
        set(_dep ${CMAKE_MATCH_1})
        if(_dep IN_LIST _layers AND NOT _dep IN_LIST _allowed)
          list(APPEND _problems "${_rel}: ${_inc} (${_layer}/ may not depend on ${_dep}/)")
        endif()
      elseif(_inc MATCHES "^#include <(dds/|bioforage\\.h>)" AND NOT _layer STREQUAL "transport")
        list(APPEND _problems "${_rel}: ${_inc} (only transport/ includes Cyclone DDS or its generated types' header)")
      endif()
    endforeach()
    # Nor calls it or names its constants: a DDS call, type or constant outside transport/ is a
    # wall with a hole (SampleInfo, WaitForAcks, Discovery: transport's own terms for them).
    if(NOT _layer STREQUAL "transport")
      flag_matches(${_file} ${_rel} "(^|[^A-Za-z0-9_])(dds_[a-z_]+\\(|DDS_[A-Z_]+)"
                   "only transport/ calls Cyclone DDS")
    endif()
  endforeach()
endforeach()
# Only transport/ links Cyclone DDS: no other layer's library may name ddsc.
foreach(_layer ${_layers})
  if(_layer STREQUAL "transport" OR NOT EXISTS ${SRC}/${_layer}/CMakeLists.txt)
    continue()
  endif()
  file(STRINGS ${SRC}/${_layer}/CMakeLists.txt _links REGEX "ddsc")
  foreach(_link ${_links})
    list(APPEND _problems "${_layer}/CMakeLists.txt: links ddsc (only transport/ links Cyclone DDS)")
  endforeach()
endforeach()
# The step classes are pure: no logging library, no file or stream I/O (their callers do every
# write: a process's main, the one-process executor).
set(_steps world/world_step agent/agent_step agent/brain supervisor/supervisor_step)
foreach(_step ${_steps})
  foreach(_ext h cc)
    set(_file ${SRC}/${_step}.${_ext})
    if(NOT EXISTS ${_file})
      continue()
    endif()
    file(STRINGS ${_file} _lines REGEX "spdlog|<fstream>|<cstdio>|<stdio.h>|fopen|ofstream|ifstream|std::filesystem|atomic_file")
    foreach(_line ${_lines})
      list(APPEND _problems "${_step}.${_ext}: ${_line} (a step logs and writes nothing)")
    endforeach()
  endforeach()
endforeach()
# Code, configs and documents name reasons, not the numbers of a tracker that is not in the
# repository: no "issue N" outside results/ (whose records keep the notes they were made with).
set(_texts "")
foreach(_dir ${_layers} tests docs configs idl scripts)
  file(GLOB_RECURSE _found ${SRC}/${_dir}/*.cc ${SRC}/${_dir}/*.h ${SRC}/${_dir}/*.md
       ${SRC}/${_dir}/*.proto ${SRC}/${_dir}/*.textproto)
  list(APPEND _texts ${_found})
endforeach()
file(GLOB _top ${SRC}/*.md)
list(APPEND _texts ${_top})
foreach(_file ${_texts})
  file(RELATIVE_PATH _rel ${SRC} ${_file})
  flag_matches(${_file} ${_rel} "[Ii]ssue [0-9]+" "say the reason, not a tracker's number")
endforeach()
if(_problems)
  list(JOIN _problems "\n  " _text)
  message(FATAL_ERROR "layering broken:\n  ${_text}")
endif()
message(STATUS "layers: every include follows the layering rule")
