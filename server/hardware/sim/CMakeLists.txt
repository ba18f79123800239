# sim backend: the robot's MuJoCo model through kme_sim (built only with KME_WITH_MUJOCO)
add_library(kme_hw_sim STATIC sim_backend.cpp)
target_link_libraries(kme_hw_sim PUBLIC kme::server_core PRIVATE kme::sim)
# make_sim_hardware (kme/server/sim_hardware.hpp): the backend around a simulator the caller made
target_include_directories(kme_hw_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_compile_features(kme_hw_sim PUBLIC cxx_std_20)
set_target_properties(kme_hw_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
kme_hardware_backend(sim kme_hw_sim)
