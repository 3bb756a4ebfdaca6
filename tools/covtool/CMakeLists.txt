add_executable(covtool main.c)
target_link_libraries(covtool PRIVATE cov::core)
install(TARGETS covtool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
