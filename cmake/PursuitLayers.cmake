# The layers of DESIGN §2, enforced: each module links only the modules its row allows, and since a module's
# headers reach only those that link it, a header included across a layer it may not use does not compile.
# pursuit_check_layers() runs at the end of the configure and stops it, naming the offending link.
set(PURSUIT_LAYERS
  "core:"
  "world:core"
  "protocol:core"
  "coordinator:core,world,protocol"
  "agents:core,world,protocol,coordinator"
  "bus:core,protocol"
  "dds:core,protocol,bus,idl"
  "runtime:core,world,protocol,coordinator,agents,bus"
  "view:core,protocol,runtime"
  "app:core,world,protocol,coordinator,agents,bus,dds,runtime,view")

function(pursuit_check_layers)
  foreach(row IN LISTS PURSUIT_LAYERS)
    string(REPLACE ":" ";" parts "${row}")
    list(GET parts 0 module)
    list(LENGTH parts n)
    set(allowed "")
    if(n GREATER 1)
      list(GET parts 1 allowed)
      string(REPLACE "," ";" allowed "${allowed}")
    endif()
    if(NOT TARGET pursuit_${module})
      message(FATAL_ERROR "PursuitLayers: module '${module}' has no target pursuit_${module}")
    endif()
    get_target_property(links pursuit_${module} LINK_LIBRARIES)
    get_target_property(interface_links pursuit_${module} INTERFACE_LINK_LIBRARIES)
    foreach(link IN LISTS links interface_links)
      if(link MATCHES "^pursuit(::|_)([a-z]+)$")
        set(used "${CMAKE_MATCH_2}")
        if(NOT used IN_LIST allowed)
          string(REPLACE ";" ", " shown "${allowed}")
          message(FATAL_ERROR "PursuitLayers: pursuit::${module} links pursuit::${used}, which DESIGN §2 does "
                              "not let it use (allowed: ${shown}; cmake/PursuitLayers.cmake)")
        endif()
      endif()
    endforeach()
  endforeach()
endfunction()
