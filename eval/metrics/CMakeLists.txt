# Placeholder: the metrics library lands here.
add_library(zoo_metrics INTERFACE)
