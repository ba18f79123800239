# kme_executor: the dependency-free, header-only motion executor for robot controllers
add_library(kme_executor INTERFACE)
add_library(kme::executor ALIAS kme_executor)
target_include_directories(kme_executor INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kme_executor INTERFACE cxx_std_17)
# no fused multiply-add in a + (b - a) * u, so targets match KME's core library bit for bit
# (GCC and Clang contract by default where the target has FMA; see the header)
target_compile_options(kme_executor INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
install(FILES include/kme/executor.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kme COMPONENT dev)
# find_package(kme) gives it as kme::executor (cmake/kmeConfig.cmake.in)
set_target_properties(kme_executor PROPERTIES EXPORT_NAME executor)
install(TARGETS kme_executor EXPORT kmeExecutorTargets COMPONENT dev)

if(KME_BUILD_TESTS)
  add_subdirectory(tests)
endif()
