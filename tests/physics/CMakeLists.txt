# Tests of include/airsusp/physics
