# the sim backend: the robot's MuJoCo model through kme_sim (built only with KME_WITH_MUJOCO);
# make_sim_hardware (kme/runtime/sim_hardware.hpp) is the backend around a simulator the caller made
add_library(kme_runtime_sim STATIC sim_backend.cpp)
add_library(kme::runtime_sim ALIAS kme_runtime_sim)
target_link_libraries(kme_runtime_sim PUBLIC kme::runtime PRIVATE kme::sim)
target_compile_features(kme_runtime_sim PUBLIC cxx_std_20)
set_target_properties(kme_runtime_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
# kme-server finds it by name with the other backends (server/hardware)
kme_hardware_backend(sim kme_runtime_sim)
