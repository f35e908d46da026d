# The fidelity of this profile, as a config file: a --config on the command line adds to
# it instead of replacing it (see config/config.yaml).
fidelity: quick
