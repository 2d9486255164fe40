# FindTinyXML: TinyXML 2.6 (Debian libtinyxml-dev), which ships a pkg-config file but no CMake
# package. Defines the imported target TinyXML::TinyXML. Installed beside tangentConfig.cmake so
# that consumers of tangent::constraints (whose SRDF reader uses it) find it the same way.
find_path(TinyXML_INCLUDE_DIR tinyxml.h)
find_library(TinyXML_LIBRARY NAMES tinyxml)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(TinyXML REQUIRED_VARS TinyXML_LIBRARY TinyXML_INCLUDE_DIR)
if(TinyXML_FOUND AND NOT TARGET TinyXML::TinyXML)
  add_library(TinyXML::TinyXML UNKNOWN IMPORTED)
  set_target_properties(TinyXML::TinyXML PROPERTIES
    IMPORTED_LOCATION "${TinyXML_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${TinyXML_INCLUDE_DIR}")
endif()
mark_as_advanced(TinyXML_INCLUDE_DIR TinyXML_LIBRARY)
