# Tests of include/airsusp/experiments
