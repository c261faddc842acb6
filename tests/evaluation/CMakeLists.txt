# The benchmark (poegrasp evaluate): objects, configurations, records, summaries, and a tiny run
# end to end through the plugin host (so the plugins must be built: the poegrasp target).
poegrasp_add_test(test_evaluation SOURCES test_evaluation.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_evaluation poegrasp)
