# Fails when a host source includes a header of a layer above its own, or of another folder of
# the same layer: the host's folders are layered (docs/architecture.md, "Layers"), and every
# include runs downward. Run by ctest as include_layers; SRC is host/src.
set(layers
  "util"
  "color dist"
  "io"
  "plugin_registry"
  "model"
  "load render"
  "animate compare"
  "cli")
set(rank 0)
foreach(layer ${layers})
  string(REPLACE " " ";" folders "${layer}")
  foreach(folder ${folders})
    set(rank_${folder} ${rank})
  endforeach()
  math(EXPR rank "${rank} + 1")
endforeach()

file(GLOB_RECURSE sources RELATIVE ${SRC} ${SRC}/*.cpp ${SRC}/*.hpp)
set(failures "")
foreach(source ${sources})
  string(REGEX MATCH "^[^/]+" folder "${source}")
  if(NOT DEFINED rank_${folder})
    string(APPEND failures "\n  host/src/${folder}/ is in no layer: add it to tests/check_layers.cmake and docs/architecture.md")
    continue()
  endif()
  file(STRINGS ${SRC}/${source} includes REGEX "^#include \"")
  foreach(line ${includes})
    string(REGEX REPLACE "^#include \"([^\"]*)\".*" "\\1" target "${line}")
    if(NOT target MATCHES "/")
      continue() # beside the source, in its own folder
    endif()
    string(REGEX MATCH "^[^/]+" to "${target}")
    if(to STREQUAL folder)
      continue()
    endif()
    if(NOT DEFINED rank_${to})
      string(APPEND failures "\n  host/src/${source} includes \"${target}\", which is in no layer")
    elseif(NOT rank_${to} LESS rank_${folder})
      string(APPEND failures "\n  host/src/${source} (layer ${rank_${folder}}) includes \"${target}\" (layer ${rank_${to}}): includes run downward only")
    endif()
  endforeach()
endforeach()
list(LENGTH sources count)
if(failures)
  message(FATAL_ERROR "include layers broken:${failures}")
endif()
message(STATUS "${count} host sources: every include runs downward")
