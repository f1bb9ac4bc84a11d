ssli_test(ssli_metrics_tests DEPS ssli_metrics nlohmann_json::nlohmann_json)
