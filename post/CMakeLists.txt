# post/: the signal-processing half of the paper (pp. 7-9) as a library, the figure set (drawn by render/), and the
# tamale-post CLI. The analysis library links no rendering or VTK; only tamale_post_figures does.
add_library(tamale_post
  fft.cpp
  series.cpp
  baseline.cpp
  spectrum.cpp
  mode_filter.cpp
  extrema.cpp
  envelope_fit.cpp
  matrix_pencil.cpp
  damping.cpp
  interface_work.cpp
  compare.cpp
  report.cpp
  riemann_exact.cpp
  column_exact.cpp
  line_csv.cpp
)
add_library(tamale::post ALIAS tamale_post)
target_link_libraries(tamale_post
  PUBLIC tamale::options Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE tamale::warnings)

add_executable(tamale-post app/main.cpp)
target_link_libraries(tamale-post PRIVATE tamale::post tamale::warnings CLI11::CLI11)

# figures.cpp belongs to the render helper; build the subcommand only once both it and tamale::render exist.
if(TARGET tamale::render AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/figures.cpp)
  add_library(tamale_post_figures figures.cpp flow_figures.cpp)
  add_library(tamale::post_figures ALIAS tamale_post_figures)
  target_link_libraries(tamale_post_figures
    PUBLIC tamale::post
    PRIVATE tamale::render tamale::warnings VTK::IOXML VTK::CommonDataModel)
  target_link_libraries(tamale-post PRIVATE tamale::post_figures)
  target_compile_definitions(tamale-post PRIVATE TAMALE_HAVE_FIGURES)
endif()

# issue 13: the Campbell diagram of tamale modal (drawn by render/)
add_library(tamale_campbell campbell.cpp)
target_link_libraries(tamale_campbell PUBLIC tamale::options PRIVATE tamale::render tamale::warnings)
