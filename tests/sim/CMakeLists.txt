# Tests of include/airsusp/sim
