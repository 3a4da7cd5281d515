# render/ tests: headless GL context, pixel placement of plotted curves, text, PNG validity and determinism.
tamale_add_test(tamale_render_tests unit
  image_png_test.cpp
  plot_test.cpp
  mesh_view_test.cpp
)
target_link_libraries(tamale_render_tests PRIVATE tamale::render)
