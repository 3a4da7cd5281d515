# render/ tests: headless GL context, pixel placement of plotted curves, text, PNG validity and determinism;
# and the figure sets of tamale-post figures on synthetic run directories (once post/ builds tamale::post_figures).
tamale_add_test(tamale_render_tests unit
  image_png_test.cpp
  plot_test.cpp
  mesh_view_test.cpp
)
target_link_libraries(tamale_render_tests PRIVATE tamale::render)

if(TARGET tamale::post_figures)
  tamale_add_test(tamale_figures_tests unit
    figures_test.cpp
    synthetic_runs.cpp
    flow_figures_test.cpp
    flow_runs.cpp
  )
  target_link_libraries(tamale_figures_tests PRIVATE tamale::post_figures tamale::render VTK::IOXML VTK::CommonDataModel)
endif()
