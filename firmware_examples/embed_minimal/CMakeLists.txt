# embed_minimal: a board program built against the *installed* xfeat-edge, nothing else.
#   cmake -S firmware_examples/embed_minimal -B build-embed -DCMAKE_PREFIX_PATH=/opt/xfeat
#   cmake --build build-embed && build-embed/embed_minimal images:frames/
cmake_minimum_required(VERSION 3.25)
project(embed_minimal LANGUAGES CXX)

find_package(xfeat-edge 0.1 REQUIRED)

add_executable(embed_minimal main.cc)
# xfeat::model: the package's model (480x360 frames). For another frame size or your own weights:
#   xfeat_generate_model(TARGET my_model FRAME_SIZE 640x480 ISA generic WEIGHTS xfeat.pt)
target_link_libraries(embed_minimal PRIVATE xfeat::pipeline xfeat::model)
