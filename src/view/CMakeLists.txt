# ---- aramis_view: Coin3D views of the models (thesis 3.5). Only this library and
# the GUI include Coin; the core layers stay headless.
find_package(Coin REQUIRED)

aramis_layer(view USES model PUBLIC_LIBS Coin::Coin SOURCES
  coin_conversions.cpp
  so_primitives.cpp
  so_robot_view.cpp
  so_instrument_view.cpp
  so_scene_view.cpp
  so_setup_view.cpp)
