# FindSuiteSparse
# ---------------
# Finds SuiteSparse's CHOLMOD and the libraries it is built on, for nsts's optional `suitesparse`
# component (nsts installs this module beside nstsConfig.cmake and uses it from there).
#
#   find_package(SuiteSparse [<version>] [REQUIRED] [QUIET]
#                [COMPONENTS CHOLMOD AMD CAMD COLAMD CCOLAMD SuiteSparse_config])
#
# Without COMPONENTS, CHOLMOD is looked for.
#
# Search, component by component, config first:
#   1. an imported target of that name already defined (SuiteSparse::CHOLMOD, ...), else
#   2. the package's own CMake config file: SuiteSparse >= 7 installs CHOLMODConfig.cmake,
#      AMDConfig.cmake, ..., SuiteSparse_configConfig.cmake with the targets SuiteSparse::CHOLMOD
#      (and SuiteSparse::CHOLMOD_static), SuiteSparse::AMD, ..., SuiteSparse::SuiteSparseConfig;
#      then a combined SuiteSparseConfig.cmake (some distributions) if it defines those targets;
#   3. else headers and libraries: SuiteSparse <= 6 (Debian 12 ships 5.12 in
#      /usr/include/suitesparse and libcholmod.so with no CMake files).
# A shared libcholmod records its own dependencies, so only it is linked. A static libcholmod.a
# also needs AMD, CAMD, COLAMD, CCOLAMD, SuiteSparse_config, METIS (if present), LAPACK/BLAS,
# OpenMP and libm: SuiteSparse::CHOLMOD then carries them as link dependencies.
#
# Imported targets (each created only if no target of that name exists yet; their include
# directories are SYSTEM for consumers, so strict warning flags never fire on SuiteSparse's
# headers):
#   SuiteSparse::CHOLMOD  SuiteSparse::AMD  SuiteSparse::CAMD  SuiteSparse::COLAMD
#   SuiteSparse::CCOLAMD  SuiteSparse::SuiteSparseConfig  (component SuiteSparse_config)
#
# Result variables:
#   SuiteSparse_FOUND              every required component was found
#   SuiteSparse_<component>_FOUND  per component
#   SuiteSparse_VERSION            from SuiteSparse_config.h beside cholmod.h (if readable)
#   SuiteSparse_CHOLMOD_VERSION    from cholmod.h / cholmod_core.h
#   SuiteSparse_INCLUDE_DIRS       include directories of the components found
#   SuiteSparse_LIBRARIES          the imported targets of the components found
#
# Hints:
#   SuiteSparse_ROOT               an install prefix (policy CMP0074), or CMAKE_PREFIX_PATH
#   CHOLMOD_DIR, AMD_DIR, ...      a SuiteSparse >= 7 config directory
#   SuiteSparse_<component>_INCLUDE_DIR, SuiteSparse_<component>_LIBRARY
#                                  cache entries of the header/library search: set to override
#   SuiteSparse_USE_STATIC_LIBS    prefer static archives in the header/library search (before the
#                                  first configure: the library paths are cached)
#   SuiteSparse_NO_CONFIG          skip step 2 (config files), e.g. to test step 3

include(FindPackageHandleStandardArgs)

set(_SuiteSparse_known CHOLMOD AMD CAMD COLAMD CCOLAMD SuiteSparse_config)

# A component's target is SuiteSparse::<component>, but SuiteSparse::SuiteSparseConfig.
function(_nsts_suitesparse_target_name component out)
  if(component STREQUAL "SuiteSparse_config")
    set(${out} SuiteSparseConfig PARENT_SCOPE)
  else()
    set(${out} ${component} PARENT_SCOPE)
  endif()
endfunction()

# Makes SuiteSparse::<name> from SuiteSparse::<name>_static when only the static one exists.
function(_nsts_suitesparse_adopt_static name)
  if(NOT TARGET SuiteSparse::${name} AND TARGET SuiteSparse::${name}_static)
    add_library(SuiteSparse::${name} INTERFACE IMPORTED)
    set_target_properties(SuiteSparse::${name} PROPERTIES
                          INTERFACE_LINK_LIBRARIES SuiteSparse::${name}_static)
  endif()
endfunction()

# Step 2a: the component's own config file (SuiteSparse >= 7). Run inside a function so that the
# config's variables (CHOLMOD_FOUND, CHOLMOD_LIBRARY, ...) stay out of the caller's scope; its
# imported targets are directory-wide.
function(_nsts_suitesparse_from_own_config component)
  _nsts_suitesparse_target_name(${component} name)
  find_package(${component} CONFIG QUIET)
  _nsts_suitesparse_adopt_static(${name})
  if(TARGET SuiteSparse::${name})
    set(_SuiteSparse_${component}_origin "config (${${component}_DIR})" PARENT_SCOPE)
  endif()
endfunction()

# Step 2b: a combined SuiteSparseConfig.cmake, looked for once.
function(_nsts_suitesparse_from_combined_config)
  find_package(SuiteSparse CONFIG QUIET COMPONENTS ${ARGN})
  foreach(component IN LISTS ARGN)
    _nsts_suitesparse_target_name(${component} name)
    _nsts_suitesparse_adopt_static(${name})
    if(TARGET SuiteSparse::${name})
      set(_SuiteSparse_${component}_origin "config (${SuiteSparse_DIR})" PARENT_SCOPE)
    endif()
  endforeach()
endfunction()

# True when `path` names a static archive (on Windows .lib is ambiguous: trust the hint).
function(_nsts_suitesparse_is_static path out)
  set(${out} FALSE PARENT_SCOPE)
  string(LENGTH "${CMAKE_STATIC_LIBRARY_SUFFIX}" suffix_length)
  string(LENGTH "${path}" length)
  if(suffix_length GREATER 0 AND length GREATER suffix_length)
    math(EXPR start "${length} - ${suffix_length}")
    string(SUBSTRING "${path}" ${start} -1 tail)
    if(tail STREQUAL CMAKE_STATIC_LIBRARY_SUFFIX AND (NOT WIN32 OR SuiteSparse_USE_STATIC_LIBS))
      set(${out} TRUE PARENT_SCOPE)
    endif()
  endif()
endfunction()

# What a static libcholmod.a was built on: sets <out> to the link items, or <missing> to what
# could not be found.
function(_nsts_suitesparse_static_cholmod_dependencies out missing_out)
  set(missing "")
  set(deps "")
  foreach(component AMD CAMD COLAMD CCOLAMD SuiteSparse_config)
    _nsts_suitesparse_target_name(${component} name)
    if(NOT TARGET SuiteSparse::${name})
      _nsts_suitesparse_from_files(${component})
    endif()
    if(TARGET SuiteSparse::${name})
      list(APPEND deps SuiteSparse::${name})
    elseif(NOT component MATCHES "^C")  # CAMD and CCOLAMD are optional in CHOLMOD's build
      list(APPEND missing ${component})
    endif()
  endforeach()
  # METIS, if CHOLMOD was built with its Partition module (SuiteSparse <= 6 links the system's;
  # a runtime-only install has just libmetis.so.5, without the libmetis.so link).
  find_library(SuiteSparse_METIS_LIBRARY NAMES metis libmetis.so.5
               DOC "METIS (used by a static CHOLMOD)")
  mark_as_advanced(SuiteSparse_METIS_LIBRARY)
  if(SuiteSparse_METIS_LIBRARY)
    list(APPEND deps "${SuiteSparse_METIS_LIBRARY}")
  elseif(NOT SuiteSparse_FIND_QUIETLY)
    message(STATUS "FindSuiteSparse: no METIS library; linking the static CHOLMOD fails if it "
                   "was built with METIS (set SuiteSparse_METIS_LIBRARY)")
  endif()
  find_package(LAPACK QUIET)
  if(LAPACK_FOUND)
    list(APPEND deps ${LAPACK_LIBRARIES})
  else()
    list(APPEND missing LAPACK)
  endif()
  get_property(languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  foreach(language CXX C)
    if(language IN_LIST languages)
      find_package(OpenMP QUIET COMPONENTS ${language})
      if(TARGET OpenMP::OpenMP_${language})
        list(APPEND deps OpenMP::OpenMP_${language})
      endif()
      break()
    endif()
  endforeach()
  if(UNIX)
    list(APPEND deps m)
  endif()
  set(${out} "${deps}" PARENT_SCOPE)
  set(${missing_out} "${missing}" PARENT_SCOPE)
endfunction()

# Step 3: header and library.
function(_nsts_suitesparse_from_files component)
  _nsts_suitesparse_target_name(${component} name)
  if(TARGET SuiteSparse::${name})
    return()
  endif()
  if(component STREQUAL "SuiteSparse_config")
    set(header SuiteSparse_config.h)
    set(library suitesparseconfig)
  else()
    string(TOLOWER "${component}" library)
    set(header ${library}.h)
  endif()
  set(names ${library} lib${library})
  if(SuiteSparse_USE_STATIC_LIBS)
    set(names ${CMAKE_STATIC_LIBRARY_PREFIX}${library}${CMAKE_STATIC_LIBRARY_SUFFIX} ${names})
  endif()
  find_path(SuiteSparse_${component}_INCLUDE_DIR NAMES ${header}
            PATH_SUFFIXES suitesparse include/suitesparse
            DOC "Directory of SuiteSparse's ${header}")
  find_library(SuiteSparse_${component}_LIBRARY NAMES ${names}
               DOC "SuiteSparse's ${library} library")
  mark_as_advanced(SuiteSparse_${component}_INCLUDE_DIR SuiteSparse_${component}_LIBRARY)
  if(NOT SuiteSparse_${component}_INCLUDE_DIR OR NOT SuiteSparse_${component}_LIBRARY)
    return()
  endif()
  set(include_dirs "${SuiteSparse_${component}_INCLUDE_DIR}")
  set(deps "")
  if(component STREQUAL "CHOLMOD")
    # cholmod.h includes SuiteSparse_config.h, which some layouts keep elsewhere.
    if(NOT EXISTS "${SuiteSparse_CHOLMOD_INCLUDE_DIR}/SuiteSparse_config.h")
      find_path(SuiteSparse_SuiteSparse_config_INCLUDE_DIR NAMES SuiteSparse_config.h
                PATH_SUFFIXES suitesparse include/suitesparse
                DOC "Directory of SuiteSparse's SuiteSparse_config.h")
      mark_as_advanced(SuiteSparse_SuiteSparse_config_INCLUDE_DIR)
      if(NOT SuiteSparse_SuiteSparse_config_INCLUDE_DIR)
        return()
      endif()
      list(APPEND include_dirs "${SuiteSparse_SuiteSparse_config_INCLUDE_DIR}")
    endif()
    _nsts_suitesparse_is_static("${SuiteSparse_CHOLMOD_LIBRARY}" static)
    if(static)
      _nsts_suitesparse_static_cholmod_dependencies(deps missing)
      if(missing)
        if(NOT SuiteSparse_FIND_QUIETLY)
          message(STATUS "FindSuiteSparse: the static ${SuiteSparse_CHOLMOD_LIBRARY} needs "
                         "${missing}, not found")
        endif()
        return()
      endif()
    endif()
  endif()
  add_library(SuiteSparse::${name} UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::${name} PROPERTIES
                        IMPORTED_LOCATION "${SuiteSparse_${component}_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${include_dirs}")
  if(deps)
    set_target_properties(SuiteSparse::${name} PROPERTIES INTERFACE_LINK_LIBRARIES "${deps}")
  endif()
  set(_SuiteSparse_${component}_origin "${SuiteSparse_${component}_LIBRARY}" PARENT_SCOPE)
endfunction()

# "#define <prefix>_MAIN_VERSION 5" ... from the first of the files that has them.
function(_nsts_suitesparse_version out prefix)
  foreach(file IN LISTS ARGN)
    if(EXISTS "${file}")
      file(STRINGS "${file}" lines REGEX "^#define ${prefix}_(MAIN|SUB|SUBSUB)_VERSION +[0-9]+")
      set(parts "")
      foreach(part MAIN SUB SUBSUB)
        if(lines MATCHES "#define ${prefix}_${part}_VERSION +([0-9]+)")
          list(APPEND parts ${CMAKE_MATCH_1})
        endif()
      endforeach()
      list(LENGTH parts count)
      if(count EQUAL 3)
        string(REPLACE ";" "." version "${parts}")
        set(${out} "${version}" PARENT_SCOPE)
        return()
      endif()
    endif()
  endforeach()
endfunction()

if(SuiteSparse_FIND_COMPONENTS)
  set(_SuiteSparse_components ${SuiteSparse_FIND_COMPONENTS})
else()
  set(_SuiteSparse_components CHOLMOD)
  # So that find_package_handle_standard_args(HANDLE_COMPONENTS) requires it.
  set(SuiteSparse_FIND_COMPONENTS CHOLMOD)
  set(SuiteSparse_FIND_REQUIRED_CHOLMOD TRUE)
endif()
set(_SuiteSparse_unknown "")
foreach(_SuiteSparse_component IN LISTS _SuiteSparse_components)
  if(NOT _SuiteSparse_component IN_LIST _SuiteSparse_known)
    list(APPEND _SuiteSparse_unknown ${_SuiteSparse_component})
  endif()
endforeach()
if(_SuiteSparse_unknown)
  list(REMOVE_ITEM _SuiteSparse_components ${_SuiteSparse_unknown})
endif()

# Steps 1 and 2a.
set(_SuiteSparse_missing "")
foreach(_SuiteSparse_component IN LISTS _SuiteSparse_components)
  _nsts_suitesparse_target_name(${_SuiteSparse_component} _SuiteSparse_name)
  set(_SuiteSparse_${_SuiteSparse_component}_origin "")
  if(NOT TARGET SuiteSparse::${_SuiteSparse_name} AND NOT SuiteSparse_NO_CONFIG)
    _nsts_suitesparse_from_own_config(${_SuiteSparse_component})
  endif()
  if(NOT TARGET SuiteSparse::${_SuiteSparse_name})
    list(APPEND _SuiteSparse_missing ${_SuiteSparse_component})
  endif()
endforeach()
# Step 2b.
if(_SuiteSparse_missing AND NOT SuiteSparse_NO_CONFIG)
  _nsts_suitesparse_from_combined_config(${_SuiteSparse_missing})
endif()
# Step 3.
foreach(_SuiteSparse_component IN LISTS _SuiteSparse_missing)
  _nsts_suitesparse_from_files(${_SuiteSparse_component})
endforeach()

# Results.
set(SuiteSparse_INCLUDE_DIRS "")
set(SuiteSparse_LIBRARIES "")
foreach(_SuiteSparse_component IN LISTS _SuiteSparse_components)
  _nsts_suitesparse_target_name(${_SuiteSparse_component} _SuiteSparse_name)
  if(TARGET SuiteSparse::${_SuiteSparse_name})
    set(SuiteSparse_${_SuiteSparse_component}_FOUND TRUE)
    list(APPEND SuiteSparse_LIBRARIES SuiteSparse::${_SuiteSparse_name})
    get_target_property(_SuiteSparse_dirs SuiteSparse::${_SuiteSparse_name}
                        INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _SuiteSparse_dirs AND TARGET SuiteSparse::${_SuiteSparse_name}_static)
      get_target_property(_SuiteSparse_dirs SuiteSparse::${_SuiteSparse_name}_static
                          INTERFACE_INCLUDE_DIRECTORIES)
    endif()
    if(_SuiteSparse_dirs)
      list(APPEND SuiteSparse_INCLUDE_DIRS ${_SuiteSparse_dirs})
    endif()
    if(NOT SuiteSparse_FIND_QUIETLY AND _SuiteSparse_${_SuiteSparse_component}_origin)
      message(STATUS "SuiteSparse ${_SuiteSparse_component}: "
                     "${_SuiteSparse_${_SuiteSparse_component}_origin}")
    endif()
  else()
    set(SuiteSparse_${_SuiteSparse_component}_FOUND FALSE)
  endif()
endforeach()
foreach(_SuiteSparse_component IN LISTS _SuiteSparse_unknown)
  set(SuiteSparse_${_SuiteSparse_component}_FOUND FALSE)
  if(NOT SuiteSparse_FIND_QUIETLY)
    message(STATUS "FindSuiteSparse: unknown component '${_SuiteSparse_component}' "
                   "(known: ${_SuiteSparse_known})")
  endif()
endforeach()
if(SuiteSparse_INCLUDE_DIRS)
  list(REMOVE_DUPLICATES SuiteSparse_INCLUDE_DIRS)
endif()

# Versions, from the headers beside cholmod.h (generator expressions stripped: exported targets
# of SuiteSparse >= 7 may carry $<BUILD_INTERFACE:...> only in their build trees).
string(GENEX_STRIP "${SuiteSparse_INCLUDE_DIRS}" _SuiteSparse_dirs)
set(_SuiteSparse_config_headers "")
set(_SuiteSparse_cholmod_headers "")
foreach(_SuiteSparse_dir IN LISTS _SuiteSparse_dirs)
  list(APPEND _SuiteSparse_config_headers "${_SuiteSparse_dir}/SuiteSparse_config.h")
  list(APPEND _SuiteSparse_cholmod_headers "${_SuiteSparse_dir}/cholmod.h"
              "${_SuiteSparse_dir}/cholmod_core.h")
endforeach()
unset(SuiteSparse_VERSION)
unset(SuiteSparse_CHOLMOD_VERSION)
_nsts_suitesparse_version(SuiteSparse_VERSION SUITESPARSE ${_SuiteSparse_config_headers})
if(SuiteSparse_CHOLMOD_FOUND)
  _nsts_suitesparse_version(SuiteSparse_CHOLMOD_VERSION CHOLMOD ${_SuiteSparse_cholmod_headers})
endif()

find_package_handle_standard_args(SuiteSparse
                                  REQUIRED_VARS SuiteSparse_LIBRARIES
                                  VERSION_VAR SuiteSparse_VERSION
                                  HANDLE_COMPONENTS)

foreach(_SuiteSparse_var _SuiteSparse_known _SuiteSparse_components _SuiteSparse_unknown
        _SuiteSparse_missing _SuiteSparse_component _SuiteSparse_name _SuiteSparse_dirs
        _SuiteSparse_dir _SuiteSparse_config_headers _SuiteSparse_cholmod_headers)
  unset(${_SuiteSparse_var})
endforeach()
foreach(_SuiteSparse_var CHOLMOD AMD CAMD COLAMD CCOLAMD SuiteSparse_config)
  unset(_SuiteSparse_${_SuiteSparse_var}_origin)
endforeach()
unset(_SuiteSparse_var)
