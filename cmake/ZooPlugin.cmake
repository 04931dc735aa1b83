# zoo_add_plugin(NAME SOURCES src... [LIBRARIES libs...] [INCLUDE_DIRS dirs...])
#
# Builds a zoo plugin: a MODULE library named libzoo_<NAME>.so that links
# only zoo::core (and what LIBRARIES adds), with every symbol resolved at link
# time (-Wl,--no-undefined) and everything but the plugin entry hidden.
# In zoo's own tree it lands in <build>/lib/zoo/plugins and is installed with
# zoo; out of tree it lands in the project's build folder, which is what
# ZOO_PLUGIN_PATH or --plugin-dir then names.
function(zoo_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;INCLUDE_DIRS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "zoo_add_plugin(${name}): SOURCES is empty")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE zoo::core)
  # A zoo_add_plugin_library goes in whole: its components register
  # themselves (ZOO_REGISTER), and nothing else may reference their objects.
  foreach(lib IN LISTS ARG_LIBRARIES)
    set(parts OFF)
    if(TARGET ${lib})
      get_target_property(parts ${lib} ZOO_PLUGIN_PARTS)
    endif()
    if(parts)
      target_link_libraries(${name} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${lib}>")
    else()
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  if(ARG_INCLUDE_DIRS)
    target_include_directories(${name} PRIVATE ${ARG_INCLUDE_DIRS})
  endif()
  target_compile_definitions(${name} PRIVATE BOOST_DLL_USE_STD_FS)
  # -fno-gnu-unique: inline statics would otherwise be STB_GNU_UNIQUE, which
  # makes dlclose a no-op and hides lifetime bugs.
  target_compile_options(${name} PRIVATE -fno-gnu-unique)
  if(NOT ZOO_FUZZ)  # (CMakeLists.txt: the fuzz build leaves the sanitizers' runtime to executables)
    target_link_options(${name} PRIVATE -Wl,--no-undefined)
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    OUTPUT_NAME "zoo_${name}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(ZOO_IN_TREE)
    set_target_properties(${name} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${ZOO_PLUGIN_OUTPUT_DIR}
      BUILD_RPATH "$ORIGIN/../.."
      INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${name} LIBRARY DESTINATION ${ZOO_PLUGIN_SUBDIR})
  else()
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  endif()
endfunction()

# zoo_add_plugin_library(NAME SOURCES a.cpp ... [INCLUDE_DIR dir]): a static
# library of a plugin's parts, built like the plugin (PIC, hidden symbols,
# -fno-gnu-unique), for linking into the plugin (zoo_add_plugin LIBRARIES,
# whole-archive: CMake 3.24) and into a test that checks those parts
# directly.
function(zoo_add_plugin_library name)
  cmake_parse_arguments(ARG "" "INCLUDE_DIR" "SOURCES" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_link_libraries(${name} PUBLIC zoo::core)
  if(ARG_INCLUDE_DIR)
    target_include_directories(${name} PUBLIC ${ARG_INCLUDE_DIR})
  endif()
  target_compile_options(${name} PRIVATE -fno-gnu-unique)
  set_target_properties(${name} PROPERTIES
    ZOO_PLUGIN_PARTS ON
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
endfunction()
