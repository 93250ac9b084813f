# data/ holds shipped layouts; generators that write them are built here.
# Regenerate the paper's warehouse with:
#   cmake --build <build> --target generate_paper_layout && <build>/data/generate_paper_layout
add_executable(generate_paper_layout paper/generate_paper_layout.cpp)
target_link_libraries(generate_paper_layout PRIVATE agvsim::io agvsim::graph fmt::fmt
                      agvsim::warnings agvsim::options)
target_compile_definitions(generate_paper_layout PRIVATE
  AGVSIM_PAPER_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/paper")
