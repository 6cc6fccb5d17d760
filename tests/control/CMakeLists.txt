# Tests of include/airsusp/control
