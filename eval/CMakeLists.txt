# eval/: everything after a model is built. One folder and one library per
# purpose; README.md draws the arrows between them. A library sees only the
# headers of the libraries it links, so an arrow the README does not draw
# fails to compile (scripts/check-layers.py checks the includes as well).
add_subdirectory(metrics)  # zoo_metrics (SDK, shared): RMSE, ADE/FDE, NLL, ...
add_subdirectory(testing)  # zoo_testing (SDK, shared): the conformance check

# Helper: a static library of one folder whose headers its users include
# by file name ("report.h").
function(zoo_eval_library name folder)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
endfunction()

# session: the common flags of every subcommand and the Session that loads
# the plugins and a config.
zoo_eval_library(zoo_session session session/cli.cpp)
target_link_libraries(zoo_session PUBLIC zoo::core Boost::program_options
  PRIVATE zoo_datasets zoo_metrics fmt::fmt)

# pipeline: a dataset and a model from their configs, training and
# evaluation of one run, ranks of data-parallel training, the check of
# the inputs a model reads.
zoo_eval_library(zoo_pipeline pipeline
  pipeline/augment.cpp
  pipeline/check_inputs.cpp
  pipeline/evaluate.cpp
  pipeline/parallel_runs.cpp
  pipeline/pipeline.cpp
  pipeline/ranks.cpp)
target_link_libraries(zoo_pipeline PUBLIC zoo_session zoo_datasets zoo_synthetic zoo_metrics zoo_testing
  PRIVATE fmt::fmt)

# report: the report of finished runs (tables, intervals, LaTeX, SVG
# figures, published figures beside ours). Reads metrics.json files only.
zoo_eval_library(zoo_report report
  report/bootstrap.cpp
  report/published.cpp
  report/published_scenes.cpp
  report/report.cpp
  report/report_columns.cpp
  report/report_datasets.cpp
  report/report_figures.cpp
  report/report_intervals.cpp
  report/report_latex.cpp
  report/report_training.cpp
  report/run_timing.cpp
  report/scene_figures.cpp
  report/svg.cpp)
target_link_libraries(zoo_report PUBLIC zoo::core PRIVATE fmt::fmt)

# experiment: experiment files, profiles and sweeps, and the runner that
# trains their runs (in parallel, resumable) and writes the report.
zoo_eval_library(zoo_experiment experiment
  experiment/experiment.cpp
  experiment/experiment_runner.cpp
  experiment/sweep.cpp)
target_link_libraries(zoo_experiment PUBLIC zoo_pipeline zoo_report PRIVATE fmt::fmt)

# command: the `zoo` subcommands, one per cmd_*.cpp, listed in main.cpp.
# All but main() is a library so that the tests link the commands.
zoo_eval_library(zoo_command command
  command/cmd_bench.cpp
  command/cmd_check.cpp
  command/cmd_config.cpp
  command/cmd_config_schema.cpp
  command/cmd_data.cpp
  command/cmd_demo.cpp
  command/cmd_eval.cpp
  command/cmd_plugins.cpp
  command/cmd_report.cpp
  command/cmd_run.cpp
  command/cmd_train.cpp
  command/op_profile.cpp)
target_link_libraries(zoo_command PUBLIC zoo_experiment PRIVATE fmt::fmt)
add_executable(zoo command/main.cpp)
target_link_libraries(zoo PRIVATE zoo_command)
set_target_properties(zoo PROPERTIES
  BUILD_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS zoo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
