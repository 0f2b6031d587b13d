# The benchmark: scenario checks, ground truth and datasets, the paper's
# metrics, the runner (planning pipeline on a worker pool) and reports.
add_library(comuros_evaluation
  src/scenario_check.cpp
  src/ground_truth.cpp
  src/dataset.cpp
  src/text_match.cpp
  src/metrics.cpp
  src/predicted_plan.cpp
  src/model_ask.cpp
  src/runner.cpp
  src/summary.cpp
  src/report_json.cpp
  src/report_table.cpp
  src/report_plot.cpp)
target_include_directories(comuros_evaluation PUBLIC include)
target_link_libraries(comuros_evaluation PUBLIC comuros_task_manager comuros_gateway comuros_scenario
                                         PRIVATE opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
target_include_directories(comuros_evaluation SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
comuros_target_defaults(comuros_evaluation)
