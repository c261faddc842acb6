# Visualisation: the headless renderer and PNG codec (test_viz), the CLI commands (viz_cli) and
# the interactive viewer in a real browser (viz_browser, skipped when chromium or node is absent).
add_library(viz_fixture STATIC viz_fixture.cpp)
target_link_libraries(viz_fixture PUBLIC poegrasp::core)
poegrasp_add_test(test_viz SOURCES test_viz.cpp LIBS viz_fixture nlohmann_json::nlohmann_json)
add_executable(make_viz_fixture make_viz_fixture.cpp)
target_link_libraries(make_viz_fixture PRIVATE viz_fixture)

find_program(POEGRASP_NODE node)
find_program(POEGRASP_CHROMIUM NAMES chromium chromium-browser)
add_test(NAME viz_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:poegrasp>
         $<TARGET_FILE:make_viz_fixture> ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(viz_cli PROPERTIES TIMEOUT 120)
add_test(NAME viz_browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:poegrasp>
         $<TARGET_FILE:make_viz_fixture> ${CMAKE_CURRENT_BINARY_DIR}/browser)
set_tests_properties(viz_browser PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77)
