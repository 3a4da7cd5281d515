# render/: headless figures (OSMesa + FreeType + libpng). The only target that links those C libraries.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)

add_library(tamale_render
  image.cpp
  png.cpp
  osmesa_context.cpp
  font.cpp
  colormap.cpp
  plot.cpp
  mesh_view.cpp
)
add_library(tamale::render ALIAS tamale_render)
target_link_libraries(tamale_render
  PUBLIC tamale::options
  PRIVATE tamale::warnings PkgConfig::OSMESA PNG::PNG Freetype::Freetype)
