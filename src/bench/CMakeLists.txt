add_library(voxbench_bench STATIC records.cpp run_columns.cpp isolate.cpp trial.cpp ground_truth.cpp store.cpp
            experiment.cpp experiment_meta.cpp runner.cpp merge.cpp export.cpp debug_planner.cpp writer_lock.cpp problem_bounds.cpp)
target_include_directories(voxbench_bench PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_bench PUBLIC cxx_std_20)
target_compile_definitions(voxbench_bench PRIVATE VOXBENCH_VERSION="${PROJECT_VERSION}")
target_link_libraries(voxbench_bench PUBLIC voxbench_planning voxbench_bounds voxbench_env
                      PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json voxbench_warnings)
