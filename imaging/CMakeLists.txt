# sdfdem_imaging: the project's pictures without a plotting tool at run time. An RGB canvas,
# text in DejaVu Sans (stb_truetype; Debian fonts-dejavu-core), colour maps and bars, axes with
# nice ticks, PNG files written atomically (stb_image_write), and on top of those x–y plots,
# scalar field maps and orthographic sphere views. Needs no solver or grid types.
find_library(STB_LIBRARY stb REQUIRED)
find_path(STB_INCLUDE_DIR stb_truetype.h PATH_SUFFIXES stb REQUIRED)
add_library(sdfdem_imaging STATIC
  canvas.cpp
  text.cpp
  colormap.cpp
  colour_bar.cpp
  ticks.cpp
  axes.cpp
  figure.cpp
  png_file.cpp
  plot.cpp
  field_map.cpp
  sphere_view.cpp)
target_include_directories(sdfdem_imaging SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(sdfdem_imaging
  PUBLIC sdfdem_core fmt::fmt
  PRIVATE ${STB_LIBRARY} sdfdem_warnings)
