# ---- aramis_view: Coin3D views of the models (thesis 3.5). Only this library and
# the GUI include Coin; aramis_core stays headless.
find_package(Coin REQUIRED)

add_library(aramis_view STATIC
  coin_conversions.cpp
  so_primitives.cpp
  so_robot_view.cpp
  so_instrument_view.cpp
  so_scene_view.cpp
  so_setup_view.cpp)
target_link_libraries(aramis_view PUBLIC aramis_core Coin::Coin)
aramis_warnings(aramis_view)
