# nsts_component_option(<VAR> <description> <out>): the cache option <VAR> of an optional
# component, AUTO / ON / OFF (default AUTO when nsts is the top-level project, OFF as a
# subproject, so that a parent pays nothing unless it asks), and in <out> the keyword for
# find_package: QUIET (AUTO: enable if found), REQUIRED (ON: configuring fails without it) or
# NONE (OFF: do not look). Any other value stops configuration with a message naming it.
function(nsts_component_option var description out)
  if(NSTS_IS_TOP_LEVEL)
    set(default AUTO)
  else()
    set(default OFF)
  endif()
  set(${var} "${default}" CACHE STRING "${description}: AUTO (if found), ON (required) or OFF")
  set_property(CACHE ${var} PROPERTY STRINGS AUTO ON OFF)
  string(TOUPPER "${${var}}" value)
  if(value STREQUAL "AUTO")
    set(${out} QUIET PARENT_SCOPE)
  elseif(value MATCHES "^(ON|YES|TRUE|Y|1)$")
    set(${out} REQUIRED PARENT_SCOPE)
  elseif(value MATCHES "^(OFF|NO|FALSE|N|0|)$")
    set(${out} NONE PARENT_SCOPE)
  else()
    message(FATAL_ERROR "${var} = '${${var}}': use AUTO, ON or OFF")
  endif()
endfunction()
