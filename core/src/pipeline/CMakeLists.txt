irbl_core_module(pipeline SOURCES failsafe_monitor.cpp robot_pipeline.cpp)
