# Storage layer (docs/storage.md): the Store API over SQLite (libsqlite3) and MySQL/MariaDB
# (MariaDB Connector/C), the schema migrations of sql/ embedded at configure time, and the recorder.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MARIADB REQUIRED IMPORTED_TARGET libmariadb)

# Embed sql/<dialect>/NNN_name.sql as data: one generated .cpp with every migration as a raw string.
set(_aramis_schema_cpp ${CMAKE_CURRENT_BINARY_DIR}/storage_schema_data.cpp)
set(_aramis_schema "// Generated from sql/ by src/storage/sources.cmake; do not edit.\n#include \"${CMAKE_CURRENT_LIST_DIR}/schema.hpp\"\nnamespace aramis::storage {\n")
foreach(_dialect sqlite mysql)
  file(GLOB _files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/sql/${_dialect}/[0-9][0-9][0-9]_*.sql)
  list(SORT _files)
  set(_expected 1)
  string(APPEND _aramis_schema "static const std::vector<Migration> k_${_dialect} = {\n")
  foreach(_f ${_files})
    get_filename_component(_name ${_f} NAME)
    string(SUBSTRING ${_name} 0 3 _num)
    math(EXPR _version "${_num}")
    if(NOT _version EQUAL _expected)
      message(FATAL_ERROR "sql/${_dialect}: migration ${_name} breaks the sequence (expected number ${_expected})")
    endif()
    math(EXPR _expected "${_expected} + 1")
    file(READ ${_f} _text)
    string(APPEND _aramis_schema "  {${_version}, \"sql/${_dialect}/${_name}\", R\"aramis_sql(${_text})aramis_sql\"},\n")
  endforeach()
  if(_expected EQUAL 1)
    message(FATAL_ERROR "sql/${_dialect}: no migration files")
  endif()
  set(_count_${_dialect} ${_expected})
  string(APPEND _aramis_schema "};\n")
endforeach()
if(NOT _count_sqlite EQUAL _count_mysql)
  message(FATAL_ERROR "sql/sqlite and sql/mysql must hold the same migration numbers")
endif()
string(APPEND _aramis_schema "const std::vector<Migration>& migrations(Dialect d) { return d == Dialect::kSqlite ? k_sqlite : k_mysql; }\n}\n")
file(WRITE ${_aramis_schema_cpp}.new "${_aramis_schema}")
configure_file(${_aramis_schema_cpp}.new ${_aramis_schema_cpp} COPYONLY)

list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/store_url.cpp
  ${CMAKE_CURRENT_LIST_DIR}/schema.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sql_store.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sqlite_connection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mysql_connection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sample_spool.cpp
  ${CMAKE_CURRENT_LIST_DIR}/recorder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/session_import.cpp
  ${_aramis_schema_cpp})
# Linked by src/CMakeLists.txt (PRIVATE: no other layer sees these headers).
list(APPEND ARAMIS_CORE_PRIVATE_LIBRARIES SQLite::SQLite3 PkgConfig::MARIADB)
