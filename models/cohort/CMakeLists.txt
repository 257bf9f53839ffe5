# screener_cohort: the synthetic cohort generator. No learning target links it
# (tests/layers_test.py checks).
screener_library(screener_cohort DEPS screener_common)
