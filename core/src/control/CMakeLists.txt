irbl_core_module(control SOURCES mpc_tracker.cpp se3_controller.cpp mixer.cpp quadrotor_model.cpp)
