# The layers of ARAMIS as CMake targets (docs/architecture.md "Layer targets").
#
#   aramis_layer(NAME [USES layer...] [SOURCES file...] [PUBLIC_LIBS lib...] [PRIVATE_LIBS lib...])
#
# makes the static library aramis_NAME (alias aramis::NAME, exported as aramis::NAME), or an interface library when
# it has no sources. Its public headers are include/aramis/NAME, and they are reachable only through a directory of
# its own, ${PROJECT_BINARY_DIR}/layer-include/NAME, that holds nothing but the link aramis/NAME. A layer's
# compilation therefore sees the headers of the layers it USES (and of what they use, linked PUBLIC), and no other:
# an include of a layer it may not use is "No such file or directory", and dropping a USES entry takes the headers
# away with the symbols. USES lists the direct edges of the graph after transitive reduction, which is what
# docs/architecture.md tabulates and tests/checks/check_layers.sh compares with the generated graph.
include_guard(GLOBAL)
include(GNUInstallDirs)

function(aramis_layer name)
  cmake_parse_arguments(L "" "" "USES;SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  set(target aramis_${name})
  set(inc ${PROJECT_BINARY_DIR}/layer-include/${name})
  file(MAKE_DIRECTORY ${inc}/aramis)
  if(NOT IS_SYMLINK ${inc}/aramis/${name})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/aramis/${name} ${inc}/aramis/${name} SYMBOLIC)
  endif()
  if(L_SOURCES)
    add_library(${target} STATIC ${L_SOURCES})
    set(scope PUBLIC)
    aramis_warnings(${target})
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(aramis::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${inc}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(ARAMIS_SANITIZER_LINK_OPTIONS)
    # A sanitizer build's installed libraries call the sanitizer runtime: a program that links them must link it.
    target_link_options(${target} INTERFACE $<INSTALL_INTERFACE:${ARAMIS_SANITIZER_LINK_OPTIONS}>)
  endif()
  foreach(dep IN LISTS L_USES)
    if(NOT TARGET aramis_${dep})
      message(FATAL_ERROR "layer ${name} uses '${dep}', which is not declared before it (src/CMakeLists.txt)")
    endif()
    target_link_libraries(${target} ${scope} aramis_${dep})
  endforeach()
  if(L_PUBLIC_LIBS)
    target_link_libraries(${target} ${scope} ${L_PUBLIC_LIBS})
  endif()
  if(L_PRIVATE_LIBS)
    target_link_libraries(${target} PRIVATE ${L_PRIVATE_LIBS})
  endif()
  set_property(GLOBAL APPEND PROPERTY ARAMIS_LAYERS ${name})
endfunction()

# The graph as built: one line "LAYER: USED..." per layer, from each target's link libraries after generation
# (so a target_link_libraries added anywhere shows up), for tests/checks/check_layers.sh.
function(aramis_write_layer_graph file)
  get_property(layers GLOBAL PROPERTY ARAMIS_LAYERS)
  set(text "")
  foreach(name IN LISTS layers)
    get_target_property(type aramis_${name} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      set(prop INTERFACE_LINK_LIBRARIES)
    else()
      set(prop LINK_LIBRARIES)
    endif()
    string(APPEND text "${name}: $<JOIN:$<FILTER:$<TARGET_PROPERTY:aramis_${name},${prop}>,INCLUDE,^aramis_>, >\n")
  endforeach()
  file(GENERATE OUTPUT ${file} CONTENT "${text}")
endfunction()
