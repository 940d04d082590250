find_package(doctest REQUIRED)
include(doctest)

file(GLOB DUSTWAKE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
add_executable(dustwake_tests ${DUSTWAKE_TEST_SOURCES})
target_include_directories(dustwake_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(dustwake_tests PRIVATE ${DUSTWAKE_WARNINGS})
target_compile_definitions(dustwake_tests PRIVATE DUSTWAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(dustwake_tests PRIVATE dustwake doctest::doctest OpenMP::OpenMP_CXX)
doctest_discover_tests(dustwake_tests)
