# Examples: small programs that use the public API only.
add_executable(reflex_controller reflex_controller.cpp)
target_link_libraries(reflex_controller PRIVATE i2a::middleware)
i2a_target_warnings(reflex_controller)
