# aramis_osmesa: the OSMesa back end of the virtual-obstacle map (docs/fluid.md). Links OSMesa (GL on Mesa's
# llvmpipe, no display); kept out of the core layers so that they stay free of GL (tests/checks layering).
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
aramis_layer(osmesa USES fluid SOURCES vobs_osmesa.cpp PRIVATE_LIBS ${OSMESA_LIBRARY})
target_include_directories(aramis_osmesa SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
