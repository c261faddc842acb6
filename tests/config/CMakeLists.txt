poegrasp_add_test(test_config SOURCES test_params.cpp test_graph.cpp LIBS GTest::gmock)
# The graph tests use the test plugins of tests/plugin.
add_dependencies(test_config testplug_good testplug_throwing testplug_bad_abi)
