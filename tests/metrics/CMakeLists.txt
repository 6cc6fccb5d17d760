# Tests of include/airsusp/metrics
airsusp_add_test(metrics_iso2631_test iso2631_test.cpp)
airsusp_add_test(metrics_run_metrics_test run_metrics_test.cpp)
