"""Statistics and fits of time series and of independent replicas."""
