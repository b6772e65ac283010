# aramis_osmesa: the OSMesa back end of the virtual-obstacle map (docs/fluid.md). Links OSMesa (GL on Mesa's
# llvmpipe, no display); kept out of aramis_core so that the core stays free of GL (tests/checks layering).
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
add_library(aramis_osmesa STATIC vobs_osmesa.cpp)
target_include_directories(aramis_osmesa SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
target_link_libraries(aramis_osmesa PUBLIC aramis_core PRIVATE ${OSMESA_LIBRARY})
aramis_warnings(aramis_osmesa)
