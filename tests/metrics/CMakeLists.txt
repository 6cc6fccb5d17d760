# Tests of include/airsusp/metrics
