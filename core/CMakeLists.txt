# deburr_core: the model, the rule base, the simulator and the score.
# Depends on Eigen and the standard library only.
add_library(deburr_core
  burr_case.cpp
  enum_names.cpp
  evaluation_result.cpp
  genes_file.cpp
  model.cpp
  numbers.cpp
  rule_base.cpp
  rule_layout.cpp
  score.cpp
  settings.cpp
  simulator.cpp
  text_file.cpp
)
deburr_include_root(deburr_core core)
target_link_libraries(deburr_core PUBLIC Eigen3::Eigen)
target_compile_options(deburr_core PRIVATE ${DEBURR_WARNINGS})
